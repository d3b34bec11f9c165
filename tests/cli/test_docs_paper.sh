#!/usr/bin/env bash
# test_docs_paper.sh: the docs test (test_docs.sh) on docs/reproduction.md
# alone, whose blocks (the fit, its hold-out check, the bands of Table 2)
# are the heaviest: the test suite runs it beside test_docs.sh, which then
# skips that file.
DOCS_SKIP= DOCS_ONLY=docs/reproduction.md exec bash "$(dirname "$0")/test_docs.sh" "$@"
