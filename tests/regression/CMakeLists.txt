# Verify scenes (configs/verify) run through the real CLI against closed forms.
wetbed_add_test(test_verify_collisions SOURCES test_verify_collisions.cpp LABELS verify)
wetbed_add_test(test_verify_oblique_settling SOURCES test_verify_oblique_settling.cpp LABELS verify)
