"""The pipeline an engineer would otherwise write with scipy, for the speed
comparison of issue 4 (and as an independent cross-check of MTVV):

  lsim for the five-dof truck (road displacement and velocity as inputs),
  lsim for the Wk weighting (its analog transfer function), numpy running RMS.

Case II of the paper (10 m slab, slope 0.005, level deck, rigid road), 8 s
at 1 ms, at several speeds. Usage: python3 bench/scipy_pipeline.py [N_CASES]
Prints seconds per case and the MTVV of each case.
"""
import sys, time
import numpy as np
from scipy import signal

m1, m2, m3, m, J = 46.0, 480.0, 945.0, 7885.0, 37432.0
k1, k2, k3, k4, k5 = 2100.0, 95e4, 48e4, 17e4, 190e4
c1, c2, c3, c4, c5 = 1.8e3, 7e3, 2e3, 14e3, 3e3
a, b, d = 0.5, 1.5, 2.0
L = b + d

# M q'' + C q' + K q = Bk xi + Bc xi', q = [y1, y2, y3, y, phi] (paper eqs. 1-5)
M = np.diag([m1, m2, m3, m, J])
def stiff(s1, s2, s3, s4, s5):
    return np.array([
        [s1, 0, 0, -s1, s1 * a],
        [0, s2 + s3, 0, -s2, s2 * d],
        [0, 0, s4 + s5, -s4, -s4 * b],
        [-s1, -s2, -s4, s1 + s2 + s4, -(a * s1 + d * s2 - b * s4)],
        [a * s1, d * s2, -b * s4, -(a * s1 + d * s2 - b * s4), a * a * s1 + d * d * s2 + b * b * s4],
    ])
K = stiff(k1, k2, k3, k4, k5)
C = stiff(c1, c2, c3, c4, c5)
Bk = np.zeros((5, 2)); Bk[1, 0] = k3; Bk[2, 1] = k5
Bc = np.zeros((5, 2)); Bc[1, 0] = c3; Bc[2, 1] = c5
Mi = np.linalg.inv(M)
A = np.block([[np.zeros((5, 5)), np.eye(5)], [-Mi @ K, -Mi @ C]])
B = np.block([[np.zeros((5, 4))], [Mi @ Bk, Mi @ Bc]])
Cout = (np.block([-Mi @ K, -Mi @ C]))[0:1, :]   # rider acceleration
Dout = (np.hstack([Mi @ Bk, Mi @ Bc]))[0:1, :]
truck = signal.StateSpace(A, B, Cout, Dout)

def wk_num_den():
    """The analog Wk weighting (ISO 2631-1 Annex A) as numerator and denominator."""
    w = lambda f: 2 * np.pi * f
    w1, w2, w3, w4, q4, w5, q5, w6, q6 = w(0.4), w(100), w(12.5), w(12.5), 0.63, w(2.37), 0.91, w(3.35), 0.91
    num = np.polymul([1, 0, 0], [w2 ** 2])
    den = np.polymul([1, np.sqrt(2) * w1, w1 ** 2], [1, np.sqrt(2) * w2, w2 ** 2])
    num = np.polymul(num, [w4 ** 2 / w3, w4 ** 2]); den = np.polymul(den, [1, w4 / q4, w4 ** 2])
    num = np.polymul(num, [1, w5 / q5, w5 ** 2]); den = np.polymul(den, [1, w6 / q6, w6 ** 2])
    return num, den

def wk():
    return signal.StateSpace(*signal.tf2ss(*wk_num_den()))
WK = wk()

def road(x):  # Case II height, level deck
    return np.where(x < 0, 0.0, np.where(x < 10.0, -0.005 * x, -0.05))

def slope(x):
    return np.where((x >= 0) & (x < 10.0), -0.005, 0.0)

def one_case(v, t):
    xf, xr = v * t, v * t - L
    u = np.column_stack([road(xf), road(xr), v * slope(xf), v * slope(xr)])
    _, acc, _ = signal.lsim(truck, u, t)
    _, aw, _ = signal.lsim(WK, acc, t)
    dt = t[1] - t[0]
    n = int(round(1.0 / dt))
    c = np.concatenate([[0.0], np.cumsum(aw ** 2)])
    run = np.sqrt((c[1:] - c[np.maximum(np.arange(1, len(c)) - n, 0)]) * dt / 1.0)
    return run.max()

if __name__ == "__main__":
    n_cases = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    t = np.arange(0, 8.0 + 1e-9, 1e-3)
    speeds = np.linspace(10, 35, n_cases)
    t0 = time.perf_counter()
    mtvv = [one_case(v, t) for v in speeds]
    el = time.perf_counter() - t0
    print(f"scipy pipeline: {el / n_cases * 1e3:.2f} ms per case ({n_cases} cases)")
    for v, x in zip(speeds, mtvv):
        print(f"  v = {v:.3f} m/s  MTVV = {x:.5f} m/s²")
