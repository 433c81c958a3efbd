# Sourced by the CLI test scripts: runs the rest of the script in a fresh
# temporary folder that is removed when it exits, and gives fail(), which
# ends the test with its message.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
