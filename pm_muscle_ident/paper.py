"""The paper's published numbers that the package compares against, in the paper's units."""

TABLE_1 = {
    # (load kg, supply bar): (b [cm/V], a [1/s]) of b/(s + a)
    (2.0, 4.5): (0.1691, 0.3641), (4.0, 4.5): (0.1464, 0.3376), (8.0, 4.5): (0.1307, 0.3190),
    (2.0, 5.0): (0.1535, 0.3303), (4.0, 5.0): (0.1439, 0.3260), (8.0, 5.0): (0.1362, 0.3307),
    (2.0, 5.5): (0.1520, 0.3216), (4.0, 5.5): (0.1478, 0.3284), (8.0, 5.5): (0.1332, 0.3137),
}
"""Table 1: the continuous first-order models, valve voltage to contraction in cm."""

MAX_GAP_OF_NOMINAL = 0.0332
"""Section 3.2: the largest gap from the nominal plant G2 to the others."""

B_MAX = 0.4112
"""Section 3.4: the stability margin of the loop-shaping design."""

PLANT_NAMES = {condition: f'G{index}' for index, condition in enumerate(TABLE_1, 1)}
"""The paper's names of the nine plants: G1-G3 at 4.5 bar (2, 4, 8 kg), G4-G6 at 5.0 bar,
G7-G9 at 5.5 bar."""

NOMINAL = 'G2'
"""Section 3.2: the nominal plant of eq. (11)."""

W1 = ((49.86,), (1.0, 0.0))
"""Section 3.3: the loop-shaping weight W1 = 49.86/s (numerator, denominator), in V/cm."""

HINF_CONTROLLER = ((-110.8, -144.0), (1.0, 6.383, 0.0))
"""Eq. (14): the reduced H∞ controller (positive feedback), V/cm."""
