#!/usr/bin/env bash
# The house checks (issue 18): formatting, clippy with every warning denied, and the API docs
# with every rustdoc warning denied. The lint policy is Cargo.toml's [workspace.lints] and
# clippy.toml; rustfmt.toml sets 100 columns. Run it locally before a commit: bash .ci/lint.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
HYDRO_SETUP_PYTHON=0 source .ci/setup.sh
if ! cargo fmt --version >/dev/null 2>&1 || ! cargo clippy --version >/dev/null 2>&1; then
  echo "lint: installing the rustfmt and clippy components"
  rustup component add rustfmt clippy
fi
cargo fmt --all --check
cargo clippy --locked --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --locked --workspace --no-deps
echo "lint: fmt, clippy and rustdoc clean"
