"""Reference data for linkwork-locomotion's ZMP preview control from scipy: the cart-table model
of Kajita et al. (2003) in Katayama's augmented form, its discrete algebraic Riccati equation
solved by `scipy.linalg.solve_discrete_are` (a generalised-eigenvalue method, independent of
the doubling algorithm linkwork uses), and the gains G_i, G_x and the preview gains G_p(j)
computed from that solution.

Cases: Kajita's parameters (T = 5 ms, z_c = 0.814 m, g = 9.81, Q_e = 1, R = 1e-6, 1.6 s) and
variations of the period, height, weights and horizon.

Run through `cargo xtask oracle locomotion`; writes crates/locomotion/tests/fixtures/preview_scipy.json.
"""

import json
import sys
from pathlib import Path

import numpy as np
import scipy
from scipy.linalg import solve_discrete_are

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
OUT = ROOT / "crates/locomotion/tests/fixtures/preview_scipy.json"

CASES = [
    dict(dt=0.005, z_c=0.814, g=9.81, q_e=1.0, q_x=[0.0, 0.0, 0.0], r=1e-6, horizon=1.6),
    dict(dt=0.01, z_c=0.814, g=9.81, q_e=1.0, q_x=[0.0, 0.0, 0.0], r=1e-6, horizon=1.6),
    dict(dt=0.005, z_c=0.6, g=9.80665, q_e=1.0, q_x=[0.0, 0.0, 0.0], r=1e-5, horizon=1.0),
    dict(dt=0.002, z_c=0.814, g=9.81, q_e=10.0, q_x=[1.0, 0.1, 0.01], r=1e-6, horizon=2.0),
    dict(dt=0.02, z_c=1.0, g=9.81, q_e=1.0, q_x=[0.0, 0.0, 0.0], r=1e-4, horizon=1.2),
]


def gains(dt, z_c, g, q_e, q_x, r, horizon):
    a = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    b = np.array([[dt**3 / 6.0], [dt * dt / 2.0], [dt]])
    c = np.array([[1.0, 0.0, -z_c / g]])
    aa = np.zeros((4, 4))
    aa[0, 0] = 1.0
    aa[0:1, 1:] = c @ a
    aa[1:, 1:] = a
    bb = np.vstack([c @ b, b])
    qq = np.diag([q_e] + list(q_x))
    rr = np.array([[r]])
    p = solve_discrete_are(aa, bb, qq, rr)
    s = np.linalg.inv(rr + bb.T @ p @ bb)
    k = s @ bb.T @ p @ aa
    ac = aa - bb @ k
    n = int(round(horizon / dt))
    x = p[:, 0:1]
    g_p = []
    for _ in range(n):
        g_p.append(float(-(s @ bb.T @ x)[0, 0]))
        x = ac.T @ x
    radius = float(max(abs(np.linalg.eigvals(ac))))
    return dict(
        p=p.tolist(),
        g_i=float(k[0, 0]),
        g_x=k[0, 1:].tolist(),
        g_p=g_p,
        spectral_radius=radius,
    )


cases = [dict(params=case, **gains(**case)) for case in CASES]
doc = {
    "generator": "xtask/oracle/locomotion.py",
    "reference": f"scipy {scipy.__version__} solve_discrete_are",
    "cases": cases,
}
OUT.write_text(json.dumps(doc, indent=1) + "\n")
print(f"wrote {len(cases)} cases to {OUT}")
