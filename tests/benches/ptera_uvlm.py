"""Time one PteraSoftware unsteady ring-vortex step on the grid and wake of `cargo bench --bench uvlm`.

Flat rectangular wing, chord 1 m, span 10 m, n_chord x n_span uniform panels, 10 m/s at 5 deg, dt = 0.01 s
(wake rows 0.1 m long), prescribed wake truncated at `rows` rows. Time per step at full wake length is the
difference of two runs (rows + 4 and rows + 12 steps) divided by 8. Usage: python ptera_uvlm.py NC NS ROWS
"""
import sys
import time

import pterasoftware as ps


def run(nc, ns, rows, steps):
    airfoil = ps.geometry.airfoil.Airfoil(name="naca0012")
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil, num_spanwise_panels=ns, chord=1.0, spanwise_spacing="uniform")
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil, num_spanwise_panels=None, chord=1.0, Lp_Wcsp_Lpp=(0.0, 10.0, 0.0))
    wing = ps.geometry.wing.Wing(wing_cross_sections=[root, tip], num_chordwise_panels=nc,
                                 chordwise_spacing="uniform")
    airplane = ps.geometry.airplane.Airplane(wings=[wing])
    op = ps.operating_point.OperatingPoint(rho=1.225, vCg__E=10.0, alpha=5.0)
    wcs_moves = [ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=c)
                 for c in (root, tip)]
    wing_move = ps.movements.wing_movement.WingMovement(base_wing=wing, wing_cross_section_movements=wcs_moves)
    plane_move = ps.movements.airplane_movement.AirplaneMovement(base_airplane=airplane, wing_movements=[wing_move])
    op_move = ps.movements.operating_point_movement.OperatingPointMovement(base_operating_point=op)
    movement = ps.movements.movement.Movement(airplane_movements=[plane_move], operating_point_movement=op_move,
                                              delta_time=0.01, num_steps=steps, max_wake_rows=rows)
    problem = ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(unsteady_problem=problem)
    t0 = time.perf_counter()
    solver.run(prescribed_wake=True, calculate_streamlines=False, show_progress=False)
    return time.perf_counter() - t0


if __name__ == "__main__":
    nc, ns, rows = (int(a) for a in sys.argv[1:4])
    run(nc, ns, 2, 3)  # numba JIT warm-up
    t1 = run(nc, ns, rows, rows + 4)
    t2 = run(nc, ns, rows, rows + 12)
    print(f"pterasoftware {ps.__version__ if hasattr(ps, '__version__') else ''} {nc * ns} panels, "
          f"{rows * ns} wake panels: {(t2 - t1) / 8 * 1e3:.1f} ms per step (runs {t1:.1f} s, {t2:.1f} s)")
