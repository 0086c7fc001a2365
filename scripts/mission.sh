#!/usr/bin/env bash
# Installs what is missing, builds Vantage in Release and runs the main job: the simulated
# active-mapping mission on the built-in facade scene, with its report in results/.
# Extra arguments are passed to `vantage simulate` (e.g. --scene car --gain rse).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build vantage_cli
cd "$VANTAGE_ROOT"
say "running: vantage simulate $*"
"$BUILD_DIR/cli/vantage" simulate "$@"
