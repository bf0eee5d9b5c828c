#!/usr/bin/env python3
"""Calibrate the simulated rig against the paper's open loop and closed loop at once.

Replays, on the plant core, the recorder's identification experiment at Table 1's nine
conditions (fitted as ``pm-muscle fit`` fits a bag) and the runs of Tables 3-5 with the paper's
H∞ law and PID and with the loop-shaping design made from those fits (the loop the nodes run
in lockstep), for the realistic model and, beside it, the ideal one.  With ``--search`` it
tunes the rig's effect scalars shared by every condition (:data:`TUNED`: the friction's
breakaway, its growth with pressure and its Stribeck drop, the valve's dead band and
hysteresis); the valve stays as calibrated against Table 1 (``ValveParameters``' defaults).
Writes
``docs/calibration.md`` and prints the tuned values as the ``REALISTIC`` block of
``pm_muscle_sim/model/effects.py``.

    python scripts/calibrate.py                    # re-check the committed rig (make calibrate)
    python scripts/calibrate.py --search --evaluations 60
"""

import argparse
import dataclasses
import math
import multiprocessing
import os
import pathlib
import platform
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import control  # noqa: E402
import numpy as np  # noqa: E402
import scipy.optimize  # noqa: E402

from pm_muscle_control.core.rational import Rational  # noqa: E402
from pm_muscle_ident.core import calibration  # noqa: E402
from pm_muscle_ident.files.case_file import BUILTIN_CASES, load_case  # noqa: E402
from pm_muscle_ident.files.models_file import Model  # noqa: E402
from pm_muscle_ident.reproduction import pipeline  # noqa: E402
from pm_muscle_sim.model import effects as effects_model, paper, units  # noqa: E402
from pm_muscle_sim.model.sensor import PotentiometerParameters  # noqa: E402

TUNED = ('friction_force', 'friction_per_pressure', 'friction_sliding_ratio', 'valve_dead_band',
         'valve_hysteresis')
"""The effect scalars the search tunes; the others stay at their committed values.

Not the potentiometer's noise nor the transport delay: :data:`NOISE_TEXT` and
:data:`DELAY_TEXT` say why."""

DELAY_TEXT = ('The transport delay is not tuned: a search over it (0.1-10 ms) drove it to '
              "0.17 ms, which the plant's 1 kHz integration rounds to none; it is fixed at "
              "one integration step, 1 ms, the DAQ's conversion and the PC's compute.")

NOISE_TEXT = ("The potentiometer's noise is not tuned: it and the rig's hunting both lift the "
              'settled RMS, which alone cannot tell them apart; a search free to raise it (to '
              '0.2 mm) explained the settled errors by a noise of 0.16 mm, six ADC counts, and '
              'took the friction away, the opposite of a rig that hunts.  It stays at the '
              "simulator's σ = {noise:.2g} mm, two counts of its 12-bit ADC over 100 mm.")

BOUNDS = {
    'friction_force': (0.5, 50.0),
    'friction_per_pressure': (1e-6, 1e-4),
    'friction_sliding_ratio': (0.3, 1.0),
    'valve_dead_band': (200.0, 2.0e4),
    'valve_hysteresis': (0.005, 0.1),
}
"""The search's limits, kept physically plausible (see :data:`BOUNDS_TEXT`)."""

BOUNDS_TEXT = ('a breakaway force of 0.5-50 N at atmospheric pressure, growing by at most '
               "10 N per bar (4 % of the contractile force's 243 N per bar, eq. 2), sliding at "
               '30-100 % of it; a dead band of at most 0.2 bar; a valve hysteresis of '
               "0.05-1 % of the 10 V range (proportional pressure valves' data sheets give up "
               'to about 1 %).')

UNITS = {'friction_force': 'N', 'friction_per_pressure': 'N/Pa', 'friction_presliding': 'm',
         'friction_elements': '-', 'friction_sliding_ratio': '-', 'valve_dead_band': 'Pa',
         'valve_hysteresis': 'V', 'supply_droop': 'Pa', 'transport_delay': 's'}


def designed_controller(identified):
    """Return the reproduction's loop-shaping design on the fits, error-driven and in SI.

    ``identified`` maps Table 1's conditions to the fitted (b [cm/V], a [1/s]); the design is
    :func:`~pm_muscle_ident.reproduction.pipeline.loop_shaping_design` with the paper's W1 on
    the min-max nominal, as ``pm-muscle reproduce`` designs it from the bags.
    """
    fits = [Model(paper.PLANT_NAMES[condition], *condition, Rational((b,), (1.0, a)))
            for condition, (b, a) in identified.items()]
    design = pipeline.loop_shaping_design(fits, control.tf(*paper.W1))
    # Positive feedback on centimetres (u = K·y) to the error-driven law on metres.
    return -control.tf(design.reduced) / units.M_PER_CM


def _positive_int(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f'must be a positive integer, got {text!r}')
    return value


def residuals(evaluation):
    """Return the search's residuals: each target's miss in units of its tolerance (0 when met).

    A settled RMS counts by log(ratio)/log(1.5), a Table 1 error by error/10 %, the H∞ law
    not below the PID by log(H∞/PID)/log(1.5) plus one; each is squared by least squares.
    """
    values = [math.log(ratio) / math.log(calibration.RMS_FACTOR)
              for ratio in evaluation.rms_ratios.values()]
    values += [error / calibration.TABLE_1_TOLERANCE
               for pair in evaluation.table_1_errors.values() for error in pair]
    settled = evaluation.settled
    for law in ('hinf', calibration.DESIGNED):
        for (case, label), _ in evaluation.better_than_pid(law).items():
            gap = math.log(settled[case, label, law] / settled[case, label, 'pid'])
            values.append(max(0.0, gap / math.log(calibration.RMS_FACTOR) + 1.0))
    return np.array(values)


def evaluate(effects, cases, pool):
    """Evaluate the rig with the paper's laws and the design made on its own fits."""
    return calibration.evaluate_rig(effects, cases, pool=pool, designer=designed_controller)


def search(start, cases, pool, evaluations):
    """Tune :data:`TUNED` from ``start`` within :data:`BOUNDS`; return the best evaluation."""
    x0 = np.log([getattr(start, name) for name in TUNED])
    low = np.log([BOUNDS[name][0] for name in TUNED])
    high = np.log([BOUNDS[name][1] for name in TUNED])
    x0 = np.clip(x0, low + 1e-9, high - 1e-9)
    best = {}

    def evaluate_at(x):
        effects = dataclasses.replace(start, **dict(zip(TUNED, map(float, np.exp(x)))))
        evaluation = evaluate(effects, cases, pool)
        r = residuals(evaluation)
        cost = float(np.sum(r ** 2))
        if not best or cost < best['cost']:
            best.update(cost=cost, evaluation=evaluation)
        print(f'evaluation: cost {cost:.2f}, {len(evaluation.misses())} targets missed, '
              + ', '.join(f'{n}={getattr(effects, n):.3g}' for n in TUNED), flush=True)
        return r

    iterations = max(1, evaluations // (len(TUNED) + 1))
    scipy.optimize.least_squares(evaluate_at, x0, bounds=(low, high), diff_step=0.1,
                                 max_nfev=iterations, method='trf')
    return best['evaluation']


def _table_1(rig, ideal):
    lines = ['| plant | load | supply | b paper | b realistic | b ideal | a paper | '
             'a realistic | a ideal |', '|---|---|---|---|---|---|---|---|---|']
    for (load, bar), (b_paper, a_paper) in paper.TABLE_1.items():
        (b, a), (eb, ea) = rig.identified[load, bar], rig.table_1_errors[load, bar]
        (bi, ai), (ebi, eai) = ideal.identified[load, bar], ideal.table_1_errors[load, bar]
        lines.append(f'| {paper.PLANT_NAMES[load, bar]} | {load:g} kg | {bar:g} bar | '
                     f'{b_paper:.4f} | {b:.4f} ({eb:+.1%}) | {bi:.4f} ({ebi:+.1%}) | '
                     f'{a_paper:.4f} | {a:.4f} ({ea:+.1%}) | {ai:.4f} ({eai:+.1%}) |')
    return '\n'.join(lines)


def _closed_loop(rig, ideal):
    lines = ['| case | run | H∞ paper | H∞ realistic | H∞ ideal | PID paper | PID realistic | '
             'PID ideal | designed realistic | designed ideal |',
             '|---|---|---|---|---|---|---|---|---|---|']
    for case, label, law in rig.settled:
        if law != 'hinf':
            continue
        cells = []
        for law_name in calibration.PAPER_LAWS:
            key = (case, label, law_name)
            cells += [f'{rig.paper[key]:.2f}',
                      f'{rig.settled[key]:.3f} (×{rig.rms_ratios[key]:.2f})',
                      f'{ideal.settled[key]:.3f} (×{ideal.rms_ratios[key]:.2f})']
        cells += [f'{evaluation.settled[case, label, calibration.DESIGNED]:.3f}'
                  for evaluation in (rig, ideal)]
        lines.append(f'| {case} | {label} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def _nominal_and_settling(rig, ideal):
    lines = []
    for title, evaluation in (('realistic', rig), ('ideal', ideal)):
        name, worst, largest = evaluation.nominal_and_gaps()
        lines.append(f"- Nominal plant of the {title} model's fits (min–max gap): **{name}**, "
                     f'largest gap {worst:.4f} (paper: {paper.NOMINAL}, '
                     f"{paper.MAX_GAP_OF_NOMINAL}); {paper.NOMINAL}'s largest gap "
                     f'{largest[paper.NOMINAL]:.4f}.')
    lines += ['', 'Median settling time into ±1 mm after each step or edge [s] (realistic '
              "model; the paper's Figures 7-8 show the PID settling more slowly):", '',
              '| case | run | H∞ | PID | PID slower |', '|---|---|---|---|---|']
    for (case, label), slower in rig.pid_slower().items():
        lines.append(f'| {case} | {label} | {rig.settling[case, label, "hinf"]:.2f} | '
                     f'{rig.settling[case, label, "pid"]:.2f} | {"yes" if slower else "NO"} |')
    return '\n'.join(lines)


def _evidence():
    """Measure, on the realistic model, the figures the explanations below quote."""
    from pm_muscle_control.core.closed_loop import simulate_loop
    from pm_muscle_control.core.laws import make_law
    from pm_muscle_ident.reproduction.sweep import local_model
    from pm_muscle_sim.model import units
    from pm_muscle_sim.model.plant import PlantParameters
    from pm_muscle_sim.model.sensor import PotentiometerParameters
    gains = {bar: local_model(4.0, bar)[0] for bar in (3.0, 5.5)}
    b_at_2kg = {bar: calibration.identify(PlantParameters(load_kg=2.0,
                                                          supply_pressure=units.bar_to_pa(bar)))[0]
                for bar in (4.5, 5.5)}
    run = load_case('case1').runs[0]
    record = simulate_loop(make_law('pid', 0.01), run.reference_generator(), 1200,
                           PlantParameters(load_kg=run.load_kg, supply_pressure=units.bar_to_pa(
                               run.supply_pressure_bar)), 0.01, sensor=PotentiometerParameters())
    error = units.m_to_mm(record.contraction - record.reference)
    tail = {t: float(np.mean(error[int(t * 100) - 20:int(t * 100)])) for t in (6.0, 9.0)}
    return gains, b_at_2kg, tail


def _static_gains(identified, load):
    """Return {supply bar: b/a [cm/V]} of the fits at ``load`` over Table 1's supplies."""
    return {bar: b / a for (kg, bar), (b, a) in identified.items() if kg == load}


def explain_misses(rig, ideal, misses):
    """Return the explanations of the targets the realistic model misses, with measurements.

    ``misses`` are the rig's missed targets (:meth:`RigEvaluation.misses`, each a
    :class:`~pm_muscle_ident.core.calibration.Miss`); a target met needs no explanation.
    """
    gains, b_at_2kg, tail = _evidence()
    explained = {
        'table 1': [m for m in misses if m.target == 'table_1'],
        'nominal': [m for m in misses if m.target == 'nominal'],
        'case1 pid': [m for m in misses if m.target == 'rms_pid' and m.where[0] == 'case1'],
        'case3 pid': [m for m in misses if m.where == ('case3', '3.0 bar', 'pid')],
    }
    bullets = []
    e_g1, ea_g1 = rig.table_1_errors[2.0, 4.5]
    e_ideal = ideal.table_1_errors[2.0, 4.5][0]
    if explained['table 1']:
        off = ', '.join(m.text.removeprefix('Table 1 ') for m in explained['table 1'])
        bullets.append(f"""\
- *Table 1 ({off})*: Table 1's b at 2 kg falls 10 % from 4.5 to 5.5 bar while at 4 and 8 kg
  it barely moves with the supply; the simulator's b at 2 kg rises instead
  ({b_at_2kg[4.5]:.4f} → {b_at_2kg[5.5]:.4f} cm/V), as the ideal model's does, and no scalar
  shared by every condition reverses that trend at one load alone (the valve's own
  calibration found the same: G1's b {e_ideal:+.1%} on the ideal model).  The effects lower
  b a little everywhere (friction and dead band take part of each PRBS swing), most at the
  lightest load, so G1's b is {e_g1:+.1%} and its a {ea_g1:+.1%} here.""")
    name, worst, _ = rig.nominal_and_gaps()
    if explained['nominal']:
        sim = {kg: _static_gains(rig.identified, kg) for kg in (2.0, 4.0, 8.0)}
        ours = ', '.join(f'{kg:g} kg {g[5.5] / g[4.5] - 1.0:+.0%}' for kg, g in sim.items())
        theirs = ', '.join(
            f'{kg:g} kg {g[5.5] / g[4.5] - 1.0:+.0%}' for kg, g in
            ((kg, _static_gains(paper.TABLE_1, kg)) for kg in (2.0, 4.0, 8.0)))
        bullets.append(f"""\
- *Eq. (11), the nominal plant ({name}, largest gap {worst:.4f})*: the gaps between the
  fits grow with how the static gain b/a moves with the supply.  From 4.5 to 5.5 bar the
  simulator's b/a rises at every load ({ours}), Table 1's hardly moves ({theirs}): the
  valve's setpoint, a fraction of the supply pressure, gives the loop more gain at a higher
  supply, and the largest gaps of the nominal are to the 5.5 bar plants.  A valve whose gain
  did not grow with the supply would in turn miss Table 5, whose PID error doubles from 5.5 to
  3.0 bar (below).""")
    if explained['case1 pid']:
        tau = (3.0 / math.log(tail[6.0] / tail[9.0]) if tail[6.0] / tail[9.0] > 1.0
               else math.nan)
        bullets.append(f"""\
- *Case 1, the PID's settled RMS*: the PID's zero −ki/kp = −0.34 rad/s nearly cancels the
  identified plant's pole, which leaves a slow closed-loop mode with a small residue; on the
  nonlinear rig the residue is not small: 6 s after the 10 mm step the PID is still
  {tail[6.0]:+.2f} mm off, 9 s after {tail[9.0]:+.2f} mm (a time constant of about
  {tau:.1f} s), inside the settled window of a 12 s run.  The effects do not change it (the
  ideal model's figures are the same within a few %): no plausible friction, dead band or
  delay speeds up that mode.  The paper's rig must have converged faster than its own
  first-order models predict.""")
    if explained['case3 pid']:
        pid_3, pid_55 = (rig.settled['case3', label, 'pid'] for label in ('3.0 bar', '5.5 bar'))
        bullets.append(f"""\
- *Case 3 at 3.0 bar, the PID's sine tracking*: the PID's error on the 0.05 Hz sine scales
  as 1/(kp·b); the simulator's local b at 4 kg falls from {gains[5.5]:.4f} to
  {gains[3.0]:.4f} cm/V between 5.5 and 3.0 bar, so its PID error grows
  {pid_3 / pid_55:.1f}× ({pid_55:.3f} → {pid_3:.3f} mm), while the paper's grows 2.2× (0.21 →
  0.46 mm): the paper's rig loses more gain at 3 bar than our valve and muscle do, and Table 1
  has no model below 4.5 bar to calibrate that on.""")
    covered = {miss for found in explained.values() for miss in found}
    others = [miss.text for miss in misses if miss not in covered]
    if others:
        bullets.append('- *Not explained here*: ' + '; '.join(others) + '.')
    return '\n'.join(bullets) or '- every target is met.'


def main(argv=None):
    """Run the calibration; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--search', action='store_true',
                        help='search from the committed rig (else only evaluate it)')
    parser.add_argument('--evaluations', type=_positive_int, default=60,
                        help='most evaluations (nine experiments and 18 runs each) to search')
    parser.add_argument('--output', type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parents[1]
                        / 'docs' / 'calibration.md',
                        help='the result to write (Markdown)')
    args = parser.parse_args(argv)
    if args.output.parent and not args.output.parent.is_dir():
        parser.error(f'{args.output.parent} is not a folder')
    cases = [load_case(name) for name in BUILTIN_CASES]
    began = time.monotonic()
    with multiprocessing.get_context('spawn').Pool(os.cpu_count() or 1) as pool:
        if args.search:
            rig = search(effects_model.REALISTIC, cases, pool, args.evaluations)
        else:
            rig = evaluate(effects_model.REALISTIC, cases, pool)
        ideal = evaluate(effects_model.IDEAL, cases, pool)
    elapsed = time.monotonic() - began
    effects = rig.effects
    parameters = '\n'.join(
        f'| `{f.name}` | {getattr(effects, f.name):.4g} | {UNITS[f.name]} | '
        + (f'tuned in [{BOUNDS[f.name][0]:g}, {BOUNDS[f.name][1]:g}]' if f.name in TUNED
           else 'fixed') + ' |'
        for f in dataclasses.fields(effects))
    misses = rig.misses()
    missed = '\n'.join(f'- {miss.text}' for miss in misses) or '- none: every target is met.'
    text = f"""# Calibration of the simulated rig

Generated by `python scripts/calibrate.py{' --search' if args.search else ''}` (`make calibrate`
re-checks it) on {platform.machine()} ({os.cpu_count()} cores, Python
{platform.python_version()}) in {elapsed:.0f} s.

The realistic model is the paper's muscle (eqs. 1-4) with our valve, as calibrated against
Table 1 alone (`ValveParameters`), plus the rig's effects of
`pm_muscle_sim/model/effects.py`: braid friction (Maxwell-slip, breakaway growing with the
pressure), the valve's dead band and hysteresis, the supply's droop under flow and the loop's
transport delay.  The effects are a few scalars shared by every condition, tuned with
`--search` against the open loop and the closed loop at once: a bounded least-squares search
over their logarithms, whose residuals are each target's miss in units of its tolerance
(Table 1's b and a within 10 %; each settled RMS of Tables 3-5 within a factor 1.5 of the
paper's; the H∞ law below the PID at every operating point, and so the loop-shaping design
that `pm-muscle reproduce` makes from the rig's own fits: eq. 11's nominal, W1 = 49.86/s,
the paper's tables show its design below its PID everywhere).  The ideal model is the same
without the effects (`model: ideal`).

Open loop: the recorder node's experiment (10 s at 0 V, a 0/10 V PRBS with a 1 s clock for
120 s, Ts = 0.01 s, the potentiometer's noise) replayed on the plant core and fitted by the
prediction-error fit of `pm-muscle fit`.  Closed loop: every run of the built-in cases
(Tables 3-5) replayed on the core with the paper's H∞ law (eq. 14), its PID and the design
made from the fits (`designed`), built as the controller node builds them; settled RMS =
eq. (15) over the settled part, in mm.

## The rig's effects

| parameter | value | unit | |
|---|---|---|---|
{parameters}

Bounds: {BOUNDS_TEXT}

{NOISE_TEXT.format(noise=units.m_to_mm(PotentiometerParameters().noise_stddev))}  {DELAY_TEXT}

## Table 1: first-order fits (b in cm/V, a in 1/s)

{_table_1(rig, ideal)}

## Tables 3-5: settled RMS [mm] (× the paper's)

{_closed_loop(rig, ideal)}

## Eq. (11) and Figures 7-8

{_nominal_and_settling(rig, ideal)}

## Targets missed by the realistic model

{missed}

## Why

{explain_misses(rig, ideal, misses)}
"""
    args.output.write_text(text, encoding='utf-8')
    print(text)
    print('effects (pm_muscle_sim/model/effects.py, REALISTIC):\n' + '\n'.join(
        f'    {f.name}={getattr(effects, f.name)!r},' for f in dataclasses.fields(effects)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
