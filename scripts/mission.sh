#!/usr/bin/env bash
# Installs what is missing, builds Vantage in Release and runs the main job.
# Extra arguments are passed to the program.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build vantage_cli
say "running: vantage info $*"
"$BUILD_DIR/cli/vantage" info "$@"
