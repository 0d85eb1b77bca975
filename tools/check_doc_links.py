#!/usr/bin/env python3
# Lists relative links and cited repository files that do not resolve in the tree: Markdown
# links and backticked paths in the docs, and file citations in code comments and scenes.
"""Check that what the docs and the code cite exists in the repository.

    tools/check_doc_links.py [--root DIR] [--docs-only] [--external DIR ...] [FILE ...]

Without FILE arguments it scans every tracked (or untracked, not ignored) text file of the
repository: Markdown files, C/C++ sources and headers, CMake files, Python and shell
scripts, CMake files and JSON scenes. It reports, one line each as `path:line: problem`:

- a Markdown link `[text](target)` whose relative target does not exist (or whose
  `#anchor` names no heading of the target Markdown file);
- a cited repository path (`framework/...`, `plugins/...`, `docs/...`, ... or a path
  starting with `./` or `../`) that does not exist, or that leaves the repository;
- a cited Markdown file (`README.md`, `docs/results/tang2017.md`) that resolves neither
  next to the citing file nor from the repository root;

In code, only comments, docstrings, prose string literals (doc strings: a literal with a
space in it) and the text of JSON scenes are read: the file names code builds are outputs,
not citations, and so are `./` paths there.

Exit status 0 when everything resolves, 1 otherwise. Generated paths (`build/...`,
`out/...`), URLs, placeholders (`<case>`, `{a,b}`, `NNNNNN`) and the files a run writes
(`summary.json`, `timing.md`, ...) are not citations and are skipped. Fuzz corpora are
skipped: their inputs are mutated text.
"""
import argparse
import fnmatch
import os
import re
import subprocess
import sys

# First path components that name folders of the repository: a path starting with one of
# these is a citation of a repository file.
REPO_DIRS = ("framework", "plugins", "tests", "configs", "docs", "bench", "tools", "examples",
             "cmake", ".ci")
DOC_EXT = (".md",)
CODE_EXT = (".cpp", ".hpp", ".h", ".c", ".cc")
SCAN_EXT = DOC_EXT + CODE_EXT + (".py", ".sh", ".json", ".txt", ".cmake", ".in", ".yml", ".yaml")
# Names a run or a tool writes, cited in the docs as outputs, not as repository files.
OUTPUT_NAMES = {"timing.md", "study.md", "summary.json", "resolved.json", "failure.json", "study_run.json",
                "scene.json", "study.json", "reference.json", "run.log", "compare.log", "wetbed.log",
                "accuracy_cost.md"}
SKIP_PREFIXES = ("tests/fuzz/corpus/",)

MD_LINK = re.compile(r"(?<!!)\[[^\]\n]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
MD_IMAGE = re.compile(r"!\[[^\]\n]*\]\(([^)\s]+)\)")
# A path-like token: letters, digits and . _ - / + * (globs), optionally a :LINE suffix.
TOKEN = re.compile(r"(?<![\w./$<{-])((?:\.{1,2}/)*[\w.+*-]+(?:/[\w.+*-]+)*/?)")


def tree_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard"],
                             check=True, capture_output=True, text=True).stdout
        files = [f for f in out.splitlines() if os.path.exists(os.path.join(root, f))]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if x not in (".git", "build") and not x.startswith("build-")]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
    return sorted(files)


def drop_ignored(root, problems):
    """Drops the problems whose path git ignores: build folders, run outputs and the files a
    script writes beside committed ones (bench/results/bench.json) are generated, not cited."""
    paths = sorted({c for _, cands in problems for c in cands})
    if not paths:
        return problems
    try:
        out = subprocess.run(["git", "-C", root, "check-ignore", "--no-index", "--stdin"], input="\n".join(paths),
                             capture_output=True, text=True).stdout
    except OSError:
        return problems
    ignored = set(out.splitlines())
    return [(m, c) for m, c in problems if not any(x in ignored for x in c)]


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to '-'."""
    h = re.sub(r"`|\*|_(?=\W)|(?<=\W)_", "", heading.strip().lower())
    h = re.sub(r"[^\w\- ]", "", h, flags=re.UNICODE)
    return h.replace(" ", "-")


class Tree:
    def __init__(self, root, files):
        self.root = root
        self.files = set(files)
        self.dirs = set()
        for f in files:
            parts = f.split("/")
            for k in range(1, len(parts)):
                self.dirs.add("/".join(parts[:k]))
        self.basenames = {os.path.basename(f) for f in files}
        self._anchors = {}
        self.external = []  # absolute folders outside the tree that citations may point into

    def is_external(self, base_dir, target):
        """True when target, read from the citing file's folder or from the root, lies in a
        folder given with --external."""
        for b in (os.path.join(self.root, base_dir), self.root):
            p = os.path.normpath(os.path.join(b, target))
            if any(p == e or p.startswith(e + os.sep) for e in self.external):
                return True
        return False

    def exists(self, rel):
        rel = rel.rstrip("/")
        if rel in ("", "."):
            return True
        if "." not in os.path.basename(rel) and rel not in self.dirs and \
                any(f.startswith(rel + ".") and "/" not in f[len(rel):] for f in self.files):
            return True  # cited without its extension
        if any(c in rel for c in "*?["):
            return any(fnmatch.fnmatch(f, rel) for f in self.files) or \
                any(fnmatch.fnmatch(d, rel) for d in self.dirs)
        return rel in self.files or rel in self.dirs

    def anchors(self, rel):
        if rel not in self._anchors:
            names = set()
            try:
                with open(os.path.join(self.root, rel), encoding="utf-8") as fh:
                    in_code = False
                    for line in fh:
                        if line.startswith("```"):
                            in_code = not in_code
                        elif not in_code and line.startswith("#"):
                            names.add(slug(line.lstrip("#")))
            except OSError:
                pass
            self._anchors[rel] = names
        return self._anchors[rel]


def normalise(base_dir, target):
    """The target relative to the repository root, or None when it leaves the repository."""
    p = os.path.normpath(os.path.join(base_dir, target)) if base_dir else os.path.normpath(target)
    if p == ".." or p.startswith("../") or os.path.isabs(p):
        return None
    return "" if p == "." else p


def is_placeholder(tok):
    return (any(c in tok for c in "<>{}$%") or re.search(r"N{3,}|X{3,}|\bK\b", tok) is not None
            or any(re.fullmatch(r"[A-Z][A-Z_]+", c) and c not in ("README", "LICENSE", "CHANGELOG")
                   for c in re.split(r"[/.]", tok)))


def check_link(tree, path, lineno, target, problems):
    def report(msg, candidates=()):
        problems.append((f"{path}:{lineno}: {msg}", list(candidates)))

    if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("//"):
        return  # URL, mailto:
    target, _, anchor = target.partition("#")
    base = os.path.dirname(path)
    if not target:  # same-file anchor
        if anchor and anchor not in tree.anchors(path):
            report(f"link anchor '#{anchor}' names no heading of this file")
        return
    rel = normalise(base, target)
    if tree.is_external(base, target):
        return
    if rel is None:
        report(f"link '{target}' leaves the repository")
    elif not tree.exists(rel):
        report(f"link '{target}' does not resolve ({rel} is not in the tree)", [rel])
    elif anchor and rel.endswith(".md") and anchor not in tree.anchors(rel):
        report(f"link anchor '{target}#{anchor}' names no heading of {rel}")


def check_token(tree, path, lineno, tok, is_code, problems, seen, in_code_block=False):
    tok = re.sub(r":\d+(-\d+)?$", "", tok).rstrip(".,;:)")
    if not tok or is_placeholder(tok) or (lineno, tok) in seen:
        return
    base = os.path.dirname(path)
    first = tok.split("/")[0]
    here = normalise(base, tok)  # the token read relative to the citing file
    candidates = [c for c in (here, normalise("", tok)) if c]

    def report(msg):
        seen.add((lineno, tok))
        problems.append((f"{path}:{lineno}: {msg}", candidates))

    if tok.startswith("./") or tok.startswith("../"):
        if in_code_block or (is_code and tok.startswith("./")):
            return  # an example's own relative path (a study file's "scene"), not a citation
        if tree.is_external(base, tok):
            return
        if here is None:
            report(f"'{tok}' is outside the repository")
        elif not tree.exists(here):
            report(f"'{tok}' does not resolve ({here} is not in the tree"
                   + ("; read from the repository root it is outside the repository)"
                      if normalise("", tok) is None else ")"))
        return
    if "/" in tok and first in REPO_DIRS:
        if not any(tree.exists(c) for c in candidates):
            report(f"cited file '{tok}' is not in the tree")
        return
    if in_code_block:
        return  # tree listings and command lines name things relative to where they stand
    if "/" in tok:
        # a path below the citing file's folder (a README naming its neighbours), else not ours
        if tok.endswith(DOC_EXT) and not any(tree.exists(c) for c in candidates):
            report(f"cited file '{tok}' resolves neither from {base or '.'}/ nor from the repository root")
        return
    name = tok
    if name in OUTPUT_NAMES or name.startswith("."):
        return
    if name.endswith(DOC_EXT):
        if not any(tree.exists(c) for c in candidates):
            report(f"cited '{name}' resolves neither from {base or '.'}/ nor from the repository root"
                   + (" (cite it by its path from the root)" if name in tree.basenames else ""))


def scan_markdown(tree, path, text, problems):
    seen = set()
    in_code = False
    for lineno, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            in_code = not in_code
            continue
        if not in_code:
            for m in list(MD_LINK.finditer(line)) + list(MD_IMAGE.finditer(line)):
                check_link(tree, path, lineno, m.group(1), problems)
            spans = re.findall(r"`([^`]+)`", line)
        else:
            spans = [line]
        for span in spans:
            for tok in TOKEN.findall(span):
                if "/" in tok or tok.endswith(DOC_EXT):
                    check_token(tree, path, lineno, tok, False, problems, seen, in_code)


def comment_lines(path, text):
    """(line number, comment text) of a source file: what its comments (and docstrings, and
    a scene's descriptions) say. Code itself is the compiler's and the tests' business: the
    file names it builds are outputs, not citations."""
    lines = text.splitlines()
    if path.endswith(".json"):
        return list(enumerate(lines, 1))
    out = []
    if path.endswith(CODE_EXT):
        in_block = False
        for k, line in enumerate(lines, 1):
            rest, said = line, []
            while rest:
                if in_block:
                    end = rest.find("*/")
                    said.append(rest if end < 0 else rest[:end])
                    if end < 0:
                        break
                    in_block, rest = False, rest[end + 2:]
                else:
                    a, b = rest.find("//"), rest.find("/*")
                    if a >= 0 and (b < 0 or a < b):
                        said.append(rest[a + 2:])
                        break
                    if b < 0:
                        break
                    in_block, rest = True, rest[b + 2:]
            if not line.lstrip().startswith("#include"):
                said += prose_literals(line, '"')
            if said:
                out.append((k, " ".join(said)))
        return out
    in_doc = False
    for k, line in enumerate(lines, 1):
        stripped = line.strip()
        quotes = stripped.count('"""') + stripped.count("'''")
        if path.endswith(".py") and (in_doc or quotes):
            out.append((k, stripped))
            if quotes % 2 == 1:
                in_doc = not in_doc
            continue
        hash_at = line.find("#")
        said = [line[hash_at + 1:]] if hash_at >= 0 else []
        if path.endswith(".py"):
            said += prose_literals(line, "\"'")
        if said:
            out.append((k, " ".join(said)))
    return out


def prose_literals(line, quotes):
    """String literals of one line that read as text (a space inside): model doc strings."""
    found = []
    for q in quotes:
        found += [m for m in re.findall(q + r"((?:[^" + q + r"\\]|\\.)*)" + q, line) if " " in m]
    return found


def scan_code(tree, path, text, problems):
    seen = set()
    for lineno, said in comment_lines(path, text):
        for tok in TOKEN.findall(said):
            if "/" in tok or tok.endswith(DOC_EXT):
                check_token(tree, path, lineno, tok, True, problems, seen)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", help="files to check (default: the whole tree)")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                    help="repository root (default: the folder above tools/)")
    ap.add_argument("--docs-only", action="store_true", help="only Markdown files")
    ap.add_argument("--external", action="append", default=[], metavar="DIR",
                    help="a folder outside the repository that citations may point into (relative to the "
                         "root or absolute; repeatable); without it every such citation is reported")
    args = ap.parse_args()
    root = os.path.abspath(args.root)
    files = tree_files(root)
    tree = Tree(root, files)
    tree.external = [os.path.normpath(os.path.join(root, e)) for e in args.external]
    if args.files:
        todo = [os.path.relpath(os.path.abspath(f), root) for f in args.files]
    else:
        todo = [f for f in files if f.endswith(DOC_EXT if args.docs_only else SCAN_EXT)
                and not f.startswith(SKIP_PREFIXES)]
    problems = []
    for path in todo:
        try:
            with open(os.path.join(root, path), encoding="utf-8") as fh:
                text = fh.read()
        except (OSError, UnicodeDecodeError) as e:
            problems.append((f"{path}: cannot read: {e}", []))
            continue
        if path.endswith(DOC_EXT):
            scan_markdown(tree, path, text, problems)
        else:
            scan_code(tree, path, text, problems)
    problems = drop_ignored(root, problems)
    for msg, _ in problems:
        print(msg)
    print(f"{len(todo)} files checked, {len(problems)} problem(s)", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
