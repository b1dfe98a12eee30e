# Sourced by speed_vs_error.sh and paper_variants.sh: runs `demcal biaxial` once per setting
# "name|arguments" into $out/<name>/, skipping a setting whose summary.json exists (written
# last and atomically), so an interrupted study resumes where it stopped.
# Needs: $demcal, $material, $out; arguments: the settings.
run_settings() {
  local s name args start
  for s in "$@"; do
    name="${s%%|*}"
    args="${s#*|}"
    if [[ -f "$out/$name/summary.json" ]]; then
      echo "$name: done before, skipped"
      continue
    fi
    echo "$name: demcal biaxial $args"
    start=$(date +%s)
    # shellcheck disable=SC2086
    "$demcal" biaxial "$material" $args --jobs 2 --no-figures --quiet --out "$out/$name" || \
      echo "$name: exit code $? (see $out/$name/summary.json)"
    echo "$name: $(( $(date +%s) - start )) s"
  done
}
