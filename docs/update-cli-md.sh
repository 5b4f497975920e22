#!/usr/bin/env bash
# Regenerates docs/cli.md from the --help texts of a built seqsim (tests/app checks it is current).
#   bash docs/update-cli-md.sh [path/to/seqsim]
set -euo pipefail
seqsim=${1:-./build/seqsim}
here=$(cd "$(dirname "$0")" && pwd)
{
  echo "# Command-line reference"
  echo
  echo "Generated from the program by \`bash docs/update-cli-md.sh\`; a test fails when it is out of date."
  for command in "" "generate " "eval " "transitions " "path " "export " "plot " "learn-fusion " "perturb " "view "; do
    echo
    echo "## seqsim ${command}--help"
    echo
    echo '```'
    $seqsim $command--help
    echo '```'
  done
} > "$here/cli.md.tmp"
mv "$here/cli.md.tmp" "$here/cli.md"
