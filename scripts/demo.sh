#!/usr/bin/env bash
# The demo: the case study, the same two brake functions first wired directly (MiL), then as
# two vECUs on a 500 kbit/s CAN bus (SiL), and the comparison of the two runs.
set -euo pipefail
cd "$(dirname "$0")/.."
vecusim=build/bin/vecusim

echo "== MiL: recuperation_control and brake_actuation wired directly (configs/recuperation_mil.toml)"
"$vecusim" run configs/recuperation_mil.toml --out results/recuperation_mil
echo
echo "== SiL: the same functions as two vECUs over CAN (configs/recuperation_sil.toml)"
"$vecusim" run configs/recuperation_sil.toml --out results/recuperation_sil
echo
echo "== MiL vs SiL"
"$vecusim" compare results/recuperation_mil results/recuperation_sil --out results/compare
echo
echo "== The case study's test cases: checks with verdicts, junit.xml (configs/tests)"
"$vecusim" test configs/tests --out results/test
echo
echo "Results:"
echo "  results/recuperation_mil/report.html   MiL run: summary, signals over time"
echo "  results/recuperation_sil/report.html   SiL run: the same, plus bus load and response times per CAN id"
echo "  results/compare/compare.html           MiL vs SiL: both signals and their difference, per signal"
echo "  (signals.csv, summary.json and can_frames.csv next to each report; compare.json next to compare.html)"
echo "  results/test/report.html               the test cases' verdicts, linking each run's report"
echo "  results/test/junit.xml                 the same for a CI server (Jenkins, GitLab)"
