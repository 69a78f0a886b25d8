#!/usr/bin/env bash
# Configures and builds the release preset (build/release). Sourced by scripts/run and scripts/test.
set -euo pipefail
cmake --preset release >/dev/null
cmake --build --preset release
