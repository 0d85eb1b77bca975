#!/usr/bin/env python3
"""Function lengths in C++ files, for keeping functions short (issue 15: none over ~120 lines in
the engine and the app). A brace block that follows a ')' (a function, a method or a lambda,
not an if/for/while/switch/catch) counts; comments and string literals are skipped. A text
heuristic, not a parser: open the code at the line it names.

    python3 tools/function_lengths.py [-n MIN] FILES...     (default MIN 100)
    python3 tools/function_lengths.py -n 80 framework/src/*/*.cpp framework/src/*/*.hpp

Prints "lines  file:line  signature", longest first."""
import re, signal, sys
signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quiet under | head
args = sys.argv[1:]; mn = 100
if '-n' in args:
    i = args.index('-n'); mn = int(args[i+1]); del args[i:i+2]
out = []
for f in args:
    src = open(f, errors='replace').read()
    # strip comments and strings
    src = re.sub(r'//[^\n]*', '', src)
    src = re.sub(r'/\*.*?\*/', lambda m: '\n' * m.group(0).count('\n'), src, flags=re.S)
    src = re.sub(r'R"(\w*)\((.*?)\)\1"', lambda m: '""' + '\n' * m.group(0).count('\n'), src, flags=re.S)
    src = re.sub(r'"(\\.|[^"\\\n])*"', '""', src)
    src = re.sub(r"'(\\.|[^'\\\n])*'", "''", src)
    stack = []; line = 1
    for i, ch in enumerate(src):
        if ch == '\n': line += 1
        elif ch == '{':
            j = i - 1
            while j >= 0 and src[j] in ' \t\n': j -= 1
            k = j
            # skip trailing qualifiers: const, noexcept, override, -> type, mutable
            head = src[max(0, i - 300):i]
            is_fn = bool(re.search(r'\)\s*(const|noexcept|override|final|mutable|\s|->\s*[\w:<>,\s\*&]+)*$', head))
            kw = re.search(r'\b(if|for|while|switch|catch)\s*\([^{};]*\)\s*$', head)
            if kw: is_fn = False
            sig = head.strip().split('\n')[-1].strip() if is_fn else ''
            # signature start line: the line of the matching '(' is approximated by the last non-empty line
            stack.append((line, is_fn, sig))
        elif ch == '}':
            if stack:
                l0, is_fn, sig = stack.pop()
                if is_fn and line - l0 + 1 >= mn:
                    out.append((line - l0 + 1, f, l0, sig[:90]))
for n, f, l, s in sorted(out, reverse=True):
    print(f'{n:5d}  {f}:{l}  {s}')
