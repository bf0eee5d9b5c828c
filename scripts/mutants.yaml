# The mutants of scripts/mutation.py (make mutation): each a file, a piece of one of its lines
# (found exactly once), its replacement, and the test files that should fail.  The first
# group are those of issue 35's audit; then the new code of issue 30, the twin and the
# external disturbances.
mutants:
  - id: residuals-dof-lags
    file: pm_muscle_ident/core/residuals.py
    find: "    dof = int(keep.sum())"
    replace: "    dof = int(keep.size)"
    tests: [test/test_residuals.py, test/test_stated_levels.py]
  - id: band-98
    file: pm_muscle_ident/core/uncertainty.py
    find: "BAND_LEVEL = 0.99"
    replace: "BAND_LEVEL = 0.98"
    tests: [test/test_uncertainty.py]
  - id: delay-bound-chi2-2
    file: pm_muscle_ident/core/selection.py
    find: "chi2_ppf(0.99, 1)"
    replace: "chi2_ppf(0.99, 2)"
    tests: [test/test_selection.py, test/test_stated_levels.py]
  - id: covariance-n
    file: pm_muscle_ident/core/fit.py
    find: "/ (samples - count)"
    replace: "/ samples"
    tests: [test/test_fit.py, test/test_stated_levels.py]
  - id: lm-predicted-factor
    file: pm_muscle_ident/core/minimize.py
    find: "    return -float(2.0 * gradient @ step + step @ gram @ step)"
    replace: "    return -float(1.0 * gradient @ step + step @ gram @ step)"
    tests: [test/test_fit.py]
  - id: records-closed-loop-inverted
    file: pm_muscle_ident/files/records.py
    find: "        return self.reference is not None"
    replace: "        return self.reference is None"
    tests: [test/test_records.py]
  - id: records-reference-root-only
    file: pm_muscle_ident/files/records.py
    find: "    namespace = command[:command.rfind('/') + 1]"
    replace: "    namespace = '/'"
    tests: [test/test_records.py]
  - id: records-reference-type-unchecked
    file: pm_muscle_ident/files/records.py
    find: "        if available.get(topic) in msgtypes:"
    replace: "        if topic in available:"
    tests: [test/test_records.py]
  - id: records-reference-at-grid-instant
    file: pm_muscle_ident/files/records.py
    find: "    held = np.searchsorted(times[order] / NS_PER_S, grid + 0.5 * sample_time,\n                           side='right') - 1\n    out = np.full"
    replace: "    held = np.searchsorted(times[order] / NS_PER_S, grid,\n                           side='right') - 1\n    out = np.full"
    tests: [test/test_records.py]
  - id: gapmetric-tol-ignored
    file: pm_muscle_control/core/robust.py
    find: "    while high - low > tol * high:"
    replace: "    while high - low > 1e-3 * high:"
    tests: [test/test_robust.py]
  - id: ncfsyn-tol-ignored
    file: pm_muscle_control/core/robust.py
    find: "    gamma = (1.0 + tol) * gamma_min"
    replace: "    gamma = (1.0 + 1e-3) * gamma_min"
    tests: [test/test_robust.py]
  - id: tally-less-or-equal
    file: pm_muscle_ident/reproduction/paper_sections.py
    find: "                    wins += value < pid_value"
    replace: "                    wins += value <= pid_value"
    tests: [test/test_paper_sections.py]
  - id: tally-whole-swapped
    file: pm_muscle_ident/reproduction/paper_sections.py
    find: "                for value, pid_value in zip(laws[law][label], pid_values):"
    replace: "                for value, pid_value in zip(laws[law][label], pid_values[::-1]):"
    tests: [test/test_paper_sections.py]
  - id: held-out-misaligned
    file: pm_muscle_ident/core/fit.py
    find: "    held_out = errors[split - (u.size - errors.size):]"
    replace: "    held_out = errors[split:]"
    tests: [test/test_fit.py]
  - id: oe-offset-from-initial-state
    file: pm_muscle_ident/core/fit.py
    find: "    return thetas, [float(own_theta[-n - 1]) for own_theta in thetas]"
    replace: "    return thetas, [float(own_theta[-n]) for own_theta in thetas]"
    tests: [test/test_fit.py]
  - id: compare-refits-first-state
    file: pm_muscle_ident/core/fit.py
    find: "            for i in range(1, states)])"
    replace: "            for i in range(0, states)])"
    tests: [test/test_fit.py]
  # Issue 35's calibration: each stated level and each count of degrees of freedom.
  - id: residuals-level-2-percent
    file: pm_muscle_ident/core/residuals.py
    find: "LEVEL = 0.01"
    replace: "LEVEL = 0.02"
    tests: [test/test_stated_levels.py]
  - id: whiteness-dof-less-two
    file: pm_muscle_ident/core/residuals.py
    find: "    whiteness_p = chi2_sf(q, lags)"
    replace: "    whiteness_p = chi2_sf(q, lags - 2)"
    tests: [test/test_stated_levels.py]
  - id: independence-toeplitz-not-centred
    file: pm_muscle_ident/core/residuals.py
    find: "    lagged = lagged - lagged.mean(axis=1, keepdims=True)"
    replace: "    lagged = lagged + 0.0"
    tests: [test/test_stated_levels.py]
  - id: region-level-98
    file: pm_muscle_ident/core/region.py
    find: "LEVEL = 0.99"
    replace: "LEVEL = 0.98"
    tests: [test/test_stated_levels.py, test/test_region.py]
  - id: spa-level-98
    file: pm_muscle_ident/core/spectral.py
    find: "LEVEL = 0.99"
    replace: "LEVEL = 0.98"
    tests: [test/test_spectral.py]
  - id: ball-boundary-covered
    file: pm_muscle_ident/reproduction/pipeline.py
    find: "    return bool(shaped_gap < radius and margin > 0.0)"
    replace: "    return bool(shaped_gap <= radius and margin > 0.0)"
    tests: [test/test_paper_sections.py]
  - id: nominal-largest-gap
    file: pm_muscle_control/core/robust.py
    find: "    index = int(np.argmin(worst))"
    replace: "    index = int(np.argmin(worst[::-1]))"
    tests: [test/test_paper_sections.py, test/test_robust.py]
  # Issue 30's new code.
  - id: scan-sorted-by-log-time
    file: pm_muscle_ident/files/mcap_scan.py
    find: "    return {topic: (np.array(times, dtype=np.int64), messages)\n            for topic, (times, messages) in found.items()}"
    replace: "    return {topic: (np.sort(np.array(times, dtype=np.int64)), [messages[i] for i in np.argsort(np.array(times, dtype=np.int64), kind='stable')])\n            for topic, (times, messages) in found.items()}"
    tests: [test/test_records.py]
  - id: sources-share-threshold
    file: pm_muscle_ident/files/records.py
    find: "        if shared:"
    replace: "        if shared > MAX_DUPLICATE_FRACTION * periods.size:"
    tests: [test/test_records.py, test/test_properties.py]
  - id: duplicates-unchecked
    file: pm_muscle_ident/files/records.py
    find: "    if duplicates > MAX_DUPLICATE_FRACTION * first.size:"
    replace: "    if duplicates > first.size:"
    tests: [test/test_records.py]
  - id: spa-pointwise-band
    file: pm_muscle_ident/core/spectral.py
    find: "    return 1.0 - (1.0 - level) / max(1, frequencies)"
    replace: "    return level"
    tests: [test/test_spectral.py]
  - id: periods-late-restarts
    file: pm_muscle_control/core/periods.py
    find: "stamp_ns < self._last_stamp - self.jump_ns:"
    replace: "stamp_ns < self._last_stamp - self.period_ns:"
    tests: [test/test_periods.py]
  - id: plant-expansion-explicit
    file: pm_muscle_sim/model/plant.py
    find: "            if expansion > 0.0:"
    replace: "            if expansion > 1e300:"
    tests: [test/test_effects.py, test/test_plant_steps.py]
  - id: plant-steps-expansion-explicit
    file: pm_muscle_sim/model/_plant_steps.c
    find: "            if (expansion > 0.0) {"
    replace: "            if (expansion > 1e300) {"
    tests: [test/test_effects.py, test/test_plant_steps.py]
  - id: delay-search-no-widening
    file: pm_muscle_ident/core/selection.py
    find: "        longest = min(allowed, 2 * longest)"
    replace: "        break"
    tests: [test/test_selection.py]
  - id: estimate-gain-unchecked
    file: pm_muscle_ident/files/models_file.py
    find: "    if not math.isclose(estimate_gain, model_gain, rel_tol=ESTIMATE_TOLERANCE):"
    replace: "    if False:"
    tests: [test/test_models_file.py]
  - id: yaml-duplicate-keys-kept
    file: pm_muscle_control/files/yaml_file.py
    find: "                if first is not key_node.start_mark:"
    replace: "                if False:"
    tests: [test/test_models_file.py]
  - id: constant-reference-any-structure
    file: pm_muscle_ident/reproduction/fitting.py
    find: "    if structure == 'bj' or not all(data.closed_loop for data in records):"
    replace: "    if True:"
    tests: [test/test_cli_fit.py]
  - id: design-region-exit-0
    file: pm_muscle_ident/tool/cli.py
    find: "    return 0 if design.robust and design.robust_to_data is not False else 1"
    replace: "    return 0 if design.robust else 1"
    tests: [test/test_cli_gap_design.py]
  - id: lock-follows-links
    file: pm_muscle_ident/session/isolation.py
    find: "_LOCK_FLAGS = os.O_RDONLY | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC"
    replace: "_LOCK_FLAGS = os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC"
    tests: [test/test_isolation.py]
  # The twin (issue 31).
  - id: twin-initial-state-first-command
    file: pm_muscle_ident/core/twin.py
    find: "    command = float(np.min(record.u) if on_stop else record.u[0])"
    replace: "    command = float(record.u[0])"
    tests: [test/test_twin.py]
  - id: twin-sandwich-white
    file: pm_muscle_ident/core/twin_fit.py
    find: "        length = _correlation_length(e)"
    replace: "        length = 1"
    tests: [test/test_twin.py]
  - id: twin-effect-held-at-default
    file: pm_muscle_ident/core/twin_fit.py
    find: "held[name] = (0.0 if zero else base_value(evaluator.base, name), reason,"
    replace: "held[name] = (base_value(evaluator.base, name), reason,"
    tests: [test/test_twin.py]
  - id: twin-interval-95
    file: pm_muscle_ident/core/twin_fit.py
    find: "Z_99 = 2.5758293035489004"
    replace: "Z_99 = 1.959963984540054"
    tests: [test/test_twin.py]
  - id: twin-file-model-ideal
    file: pm_muscle_ident/files/twin_file.py
    find: "{'ros__parameters': {'model': 'realistic', **groups}}"
    replace: "{'ros__parameters': {'model': 'ideal', **groups}}"
    tests: [test/test_cli_twin.py]
  - id: twin-validation-own-fit-dropped
    file: pm_muscle_ident/reproduction/twin_checks.py
    find: "    if linear is None and note == NO_ESTIMATION_RECORD:"
    replace: "    if False:"
    tests: [test/test_cli_twin.py]
  # The external disturbances (issue 32).
  - id: force-sign-flipped
    file: pm_muscle_sim/model/plant.py
    find: "params.load_kg * units.STANDARD_GRAVITY + external_force,"
    replace: "params.load_kg * units.STANDARD_GRAVITY - external_force,"
    tests: [test/test_disturbances.py]
  - id: change-a-period-late
    file: pm_muscle_control/core/closed_loop.py
    find: "        for change in pending.get(k, ()):"
    replace: "        for change in pending.get(k - 1, ()):"
    tests: [test/test_disturbances.py, test/test_cli_experiment.py]
  - id: pulse-not-restored
    file: pm_muscle_sim/model/disturbances.py
    find: "                force = before"
    replace: "                force = item.force_n"
    tests: [test/test_disturbances.py]
  - id: recovery-from-the-last-outside
    file: pm_muscle_control/core/closed_loop.py
    find: "            recovery = float(outside[-1] + 2) * ts"
    replace: "            recovery = float(outside[-1] + 1) * ts"
    tests: [test/test_disturbances.py, test/test_disturbance_sections.py]
  - id: nan-force-used
    file: pm_muscle_sim/ros/simulator_node.py
    find: "    return (value, None) if math.isfinite(value) else"
    replace: "    return (value, None) if True else"
    tests: [test/test_simulator_node.py]
