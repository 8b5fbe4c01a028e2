"""Make examples/measurements.csv (and measurements_zone.csv): synthetic pure-shear
measurements of the gel in gel.toml.

The "true" intrinsic toughness is Gamma_ss(v) = 1 J/m^2 (v / 1 mm/s)^0.05 (a mildly
rate-dependent fracture process).  For each speed the strip is solved directly (immersed
faces, plane stress, no cohesive zone) and the applied strain that gives J* = Gamma_ss is
eps_inf = sqrt(Gamma_ss / (4 G h Lambda)), written with 4 significant digits as a
measurement would be.  ``ngcrack toughness --data measurements.csv --material gel.toml``
should give Gamma_ss back.

measurements_zone.csv: the same gel with a solvent-permeable cohesive zone of l_c =
ZONE_LENGTH (immersed faces; Section 5) and the same Gamma_ss(v); for each speed the
strain with J*_tip = Gamma_ss is found by direct solves (from the zone table's estimate,
then eps <- eps sqrt(Gamma_ss / J*_tip) until J*_tip = Gamma_ss to 1e-6), and the
crack-tip opening delta_f of that solve is written as ``tip_opening`` (4 digits, um).
``ngcrack toughness --data measurements_zone.csv --material gel.toml`` should give
Gamma_ss and l_c back from the openings alone (6.7, 6.8).

paam_pure_shear.csv: the polyacrylamide sheet of paam_sheet.toml (h = 5 mm, D* measured in
3D) torn at three crack speeds, 1, 10 and 100 mm/min, two specimens each, with the standard
uncertainties of a bench test (strain_error 0.002 from the grip displacement, speed_error 5 %
from the crack-tip tracking), all in mm/min.  The "true" toughness is PAAM_GAMMA(v) = 2 J/m^2
(v / 10 mm/min)^0.1; each strain is sqrt(Gamma_ss / (4 G h Lambda)) with Lambda from the shipped
table, moved by a fixed scatter of -1 to +1 of its strain_error (the two specimens of a speed
on either side), 4 digits.

    OPENBLAS_NUM_THREADS=1 python examples/make_measurements.py [--zone-only | --paam-only]
"""

import dataclasses
import math
import sys
from pathlib import Path

import ngcrack as nc
from ngcrack.studies.units import Experiment, load_material

HERE = Path(__file__).resolve().parent
SPEEDS_MM_S = (0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)
ZONE_LENGTH = 0.1e-6  # l_c = G/k (m) of measurements_zone.csv (gel.toml's comment): l_c/h = 1e-5


def gamma(speed):
    """The toughness the measurements are made from, J/m^2 (speed in m/s)."""
    return 1.0 * (speed / 1e-3) ** 0.05


def zone_measurements():
    """measurements_zone.csv: strains and tip openings with the permeable cohesive zone."""
    from ngcrack.studies.toughness import ToughnessTable, predict

    material, specimen = load_material(HERE / "gel.toml")
    e = Experiment(dataclasses.replace(material, cohesive_length=ZONE_LENGTH), specimen)
    lc = e.lc_over_h()
    lines = ["crack_speed,applied_strain,tip_opening"]
    for v_mm in SPEEDS_MM_S:
        v = v_mm * 1e-3
        (row,) = predict(e, ToughnessTable(constant=gamma(v)), [v], faces="immersed")
        strain = row["applied_strain"]
        for _ in range(10):
            r = nc.solve(nc.StripProblem(peclet=e.peclet(v), poisson_ratio=material.poisson_ratio,
                                         applied_strain=strain, cohesive_length=lc),
                         keep_solution=False, snapshot=False)
            j_star = r.J_over_Je * e.applied_J(strain)
            if abs(j_star / gamma(v) - 1) < 1e-6:
                break
            strain *= math.sqrt(gamma(v) / j_star)
        opening = r.delta_tip_norm * e.h * strain
        lines.append(f"{v_mm:g} mm/s,{strain:.4g},{opening * 1e6:.4g} um")
        print(f"{v_mm:g} mm/s  Pe = {e.peclet(v):.3g}  J*_tip/J_e = {r.J_over_Je:.5f}  Gamma = "
              f"{gamma(v):.4f} J/m^2  strain = {strain:.4g}  opening = {opening * 1e6:.4g} um", flush=True)
    (HERE / "measurements_zone.csv").write_text("\n".join(lines) + "\n")


PAAM_SPEEDS_MM_MIN = (1.0, 10.0, 100.0)
PAAM_SCATTER = ((-0.8, 0.6), (0.9, -0.5), (-0.3, 1.0))
"""The strain offsets of the two specimens at each speed, in units of their strain_error."""
PAAM_STRAIN_ERROR = 0.002
PAAM_SPEED_ERROR = 0.05  # relative


def paam_gamma(speed):
    """The toughness paam_pure_shear.csv is made from, J/m^2 (speed in m/s)."""
    return 2.0 * (speed / (10e-3 / 60)) ** 0.1


def paam_measurements():
    """paam_pure_shear.csv: the polyacrylamide sheet of paam_sheet.toml, three speeds, two
    specimens each, with error columns, in mm/min."""
    from ngcrack.studies.theory import LinearTheory

    e = Experiment(*load_material(HERE / "paam_sheet.toml"))
    theory = LinearTheory(poisson_ratio=e.material.poisson_ratio)
    lines = ["crack_speed,applied_strain,speed_error,strain_error"]
    for v_mm_min, scatter in zip(PAAM_SPEEDS_MM_MIN, PAAM_SCATTER):
        v = v_mm_min * 1e-3 / 60
        lam = float(theory.no_zone(e.peclet(v))[0][0])
        exact = e.strain_for(paam_gamma(v) / lam)
        for offset in scatter:
            strain = exact + offset * PAAM_STRAIN_ERROR
            lines.append(f"{v_mm_min:g} mm/min,{strain:.4g},{PAAM_SPEED_ERROR * v_mm_min:.2g} mm/min,"
                         f"{PAAM_STRAIN_ERROR:g}")
        print(f"{v_mm_min:g} mm/min  Pe = {e.peclet(v):.3g}  Lambda = {lam:.5f}  Gamma = {paam_gamma(v):.4f} "
              f"J/m^2  strain = {exact:.4g}")
    (HERE / "paam_pure_shear.csv").write_text("\n".join(lines) + "\n")


def main():
    if "--paam-only" in sys.argv:
        paam_measurements()
        return
    if "--zone-only" not in sys.argv:
        no_zone_measurements()
    zone_measurements()
    paam_measurements()


def no_zone_measurements():
    e = Experiment(*load_material(HERE / "gel.toml"))
    lines = ["crack_speed,applied_strain"]
    for v_mm in SPEEDS_MM_S:
        v = v_mm * 1e-3
        lam = nc.solve(nc.StripProblem(peclet=e.peclet(v), poisson_ratio=e.material.poisson_ratio),
                       keep_solution=False, snapshot=False).J_over_Je
        strain = e.strain_for(gamma(v) / lam)
        lines.append(f"{v_mm:g} mm/s,{strain:.4g}")
        print(f"{v_mm:g} mm/s  Pe = {e.peclet(v):.3g}  Lambda = {lam:.5f}  Gamma = {gamma(v):.4f} J/m^2  "
              f"strain = {strain:.4g}")
    (HERE / "measurements.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
