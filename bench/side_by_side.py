"""bridgebump against the pipelines an expert would write in Python, side by
side, one core each: the paper's Case II sweep (five-dof truck, 10 m slab,
level deck, rigid road, 8 s at 1 ms; Wk, running RMS over 1 s, MTVV, the
vibration frequency by FFT refined on the DTFT, the tire-force maximum).

  numpy/scipy: one matrix exponential for the sweep (first-order hold), the
    truck in modal coordinates as one `lfilter` recurrence per mode, Wk as
    `sosfilt` (bilinear transform of the analog weighting), the running RMS
    from a cumulative sum, `rfft` with parabolic and DTFT refinement;
  numba: the modal inputs by one matrix product, then the recurrences,
    outputs, weighting, running RMS and extremes fused in one @njit loop per
    case; the FFT by numpy and the DTFT refinement by an @njit phasor loop;
  bridgebump: `sweep --threads 1` over the same grid (exact breakpoints,
    exact Wk in the state space, unilateral contact that never lifts here),
    twice: as the sweep runs (rows that differ only in the slope superposed
    from two simulations a speed) and with `--simulate-each` (a simulation
    per case, like the Python pipelines; they could superpose too).

Usage (needs numpy, scipy, numba; pins itself to one core and one BLAS thread):
  python3 bench/side_by_side.py [N_SPEEDS] [N_SLOPES]
Prints seconds per case of each and the per-core ratios, and the largest
MTVV difference between the three (the Python pipelines sample the road at
the steps, so they differ from the exact answer by O(dt)).
"""
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")
try:
    os.sched_setaffinity(0, {0})
except (AttributeError, OSError):
    pass

import csv, subprocess, sys, tempfile, time
from pathlib import Path

import numpy as np
from scipy import linalg, signal
import numba

ROOT = Path(__file__).resolve().parent.parent
DT, T_END, SLAB_M = 1e-3, 8.0, 10.0

# The five-dof truck and Wk of the scipy pipeline (the paper's eqs. 1-5).
sys.path.insert(0, str(Path(__file__).resolve().parent))
from scipy_pipeline import M, K, C, Bk, Bc, L, k3, k5, c3, c5, wk_num_den  # noqa: E402

Mi = np.linalg.inv(M)
A = np.block([[np.zeros((5, 5)), np.eye(5)], [-Mi @ K, -Mi @ C]])
B = np.block([[np.zeros((5, 4))], [Mi @ Bk, Mi @ Bc]])  # inputs [xf, xr, xf', xr']
# Outputs: rider acceleration; front and rear tire forces (compression, dynamic part).
Cy = np.zeros((3, 10)); Dy = np.zeros((3, 4))
Cy[0] = np.hstack([-Mi @ K, -Mi @ C])[0]; Dy[0] = np.hstack([Mi @ Bk, Mi @ Bc])[0]
Cy[1, 1], Cy[1, 6], Dy[1, 0], Dy[1, 2] = -k3, -c3, k3, c3
Cy[2, 2], Cy[2, 7], Dy[2, 1], Dy[2, 3] = -k5, -c5, k5, c5
STATIC_N = np.array([38120.0, 53660.0])  # approximate static loads (for F_max only)

# One matrix exponential for the whole sweep: the first-order-hold step.
n_x, n_u = 10, 4
E = np.zeros((n_x + 2 * n_u, n_x + 2 * n_u))
E[:n_x, :n_x] = A * DT; E[:n_x, n_x:n_x + n_u] = B * DT; E[n_x:n_x + n_u, n_x + n_u:] = np.eye(n_u)
F = linalg.expm(E)
PHI, G0, G1 = F[:n_x, :n_x], F[:n_x, n_x:n_x + n_u], F[:n_x, n_x + n_u:]  # x+ = PHI x + G0 u + G1 (u+ - u)
LAM, V = np.linalg.eig(PHI)
Vi = np.linalg.inv(V)
G0M, G1M, CM = Vi @ G0, Vi @ G1, Cy @ V
# The modal input matrices as real stacks [Re; Im] (real BLAS products: a
# complex-by-real product takes numpy's slow path).
G0R = np.vstack([G0M.real, G0M.imag])
G1R = np.vstack([G1M.real, G1M.imag])


def modal_drive(u):
    """The modal input of each step, G0·u_k + G1·(u_k+1 − u_k), complex (n_x × n−1)."""
    r = G0R @ u[:, :-1] + G1R @ np.diff(u, axis=1)
    return r[:n_x] + 1j * r[n_x:]


def wk_sos():
    z, p, k = signal.tf2zpk(*wk_num_den())
    zd, pd, kd = signal.bilinear_zpk(z, p, k, 1.0 / DT)
    return signal.zpk2sos(zd, pd, kd)


SOS = wk_sos()
T = np.arange(0.0, T_END + DT / 2, DT)
N_TAU = int(round(1.0 / DT))


def inputs(v, theta):
    """Road heights and rates under the front and rear wheels at the samples."""
    def z(x):
        return np.where(x < 0, 0.0, -theta * np.clip(x, 0.0, SLAB_M))

    def s(x):
        return np.where((x >= 0) & (x < SLAB_M), -theta, 0.0)

    xf, xr = v * T, v * T - L
    return np.vstack([z(xf), z(xr), v * s(xf), v * s(xr)])


def vertex(ym, y0, yp):
    dd = ym - 2 * y0 + yp
    return float(np.clip(0.5 * (ym - yp) / dd, -1, 1)) if dd < 0 else 0.0


def frequency_hz(x, dtft):
    """Largest peak of |DTFT| of x (mean removed): rfft bins, a parabola, then
    the DTFT on 12 points df/8 apart and on 3 points df/64 apart (the peak
    bridgebump's four-point search finds); `dtft(x, grid)` evaluates |DTFT|
    on a grid of frequencies."""
    x = x - x.mean()
    nfft = 1 << (len(x) - 1).bit_length()
    mag = np.abs(np.fft.rfft(x, nfft))
    k = int(np.argmax(mag[1:])) + 1
    df = 1.0 / (nfft * DT)
    f0 = (k + vertex(mag[k - 1], mag[k], mag[k + 1])) * df
    for h, npts in ((df / 8, 12), (df / 64, 3)):
        grid = f0 + (np.arange(npts) - (npts - 1) / 2) * h
        y = dtft(x, grid)
        i = int(np.clip(np.argmax(y[1:-1]) + 1, 1, npts - 2))
        f0 = max(grid[i] + vertex(y[i - 1], y[i], y[i + 1]) * h, 0.0)
    return f0


def dtft_zoom(x, grid):
    """|DTFT| on an evenly spaced grid by scipy's chirp-z zoom FFT."""
    h = grid[1] - grid[0]
    return np.abs(signal.zoom_fft(x, [grid[0], grid[-1] + h], m=len(grid), fs=1.0 / DT, endpoint=False))


@numba.njit(cache=True)
def dtft_numba(x, grid):
    """|DTFT| by one rotating phasor per frequency (a Goertzel-like loop)."""
    out = np.empty(len(grid))
    for g in range(len(grid)):
        w = -2.0 * np.pi * grid[g] * DT
        cr, ci = np.cos(w), np.sin(w)
        pr, pi_ = 1.0, 0.0
        sr, si = 0.0, 0.0
        for k in range(len(x)):
            sr += x[k] * pr
            si += x[k] * pi_
            pr, pi_ = pr * cr - pi_ * ci, pr * ci + pi_ * cr
        out[g] = np.hypot(sr, si)
    return out


def case_scipy(v, theta):
    u = inputs(v, theta)
    drive = modal_drive(u)
    q = np.empty((n_x, len(T)), dtype=complex)
    q[:, 0] = 0.0
    for p in range(n_x):
        q[p, 1:] = signal.lfilter([1.0], [1.0, -LAM[p]], drive[p])
    y = (CM @ q).real + Dy @ u
    acc, forces = y[0], y[1:]
    aw = signal.sosfilt(SOS, acc)
    c = np.concatenate([[0.0], np.cumsum(aw * aw)])
    idx = np.arange(1, len(c))
    run = np.sqrt((c[idx] - c[np.maximum(idx - N_TAU, 0)]) * DT)
    return run.max(), frequency_hz(acc, dtft_zoom), (forces.max(axis=1) + STATIC_N).max()


@numba.njit(cache=True, fastmath=False)
def fused(u, drive, lam, cm, dy, sos, n_tau, dt, acc_out):
    n = u.shape[1]
    nx = lam.shape[0]
    q = np.zeros(nx, dtype=np.complex128)
    ns = sos.shape[0]
    zi = np.zeros((ns, 2))
    ring = np.zeros(n_tau)
    run_sum, mtvv = 0.0, 0.0
    f0, f1 = -1e300, -1e300
    for k in range(n):
        if k > 0:
            for p in range(nx):
                q[p] = lam[p] * q[p] + drive[p, k - 1]
        y0, y1, y2 = 0.0, 0.0, 0.0
        for p in range(nx):
            qp = q[p]
            y0 += (cm[0, p] * qp).real
            y1 += (cm[1, p] * qp).real
            y2 += (cm[2, p] * qp).real
        for j in range(4):
            y0 += dy[0, j] * u[j, k]
            y1 += dy[1, j] * u[j, k]
            y2 += dy[2, j] * u[j, k]
        acc_out[k] = y0
        if y1 > f0:
            f0 = y1
        if y2 > f1:
            f1 = y2
        # Wk: transposed direct form II biquads.
        x = y0
        for s_ in range(ns):
            b0, b1, b2, a0, a1, a2 = sos[s_]
            out = b0 * x + zi[s_, 0]
            zi[s_, 0] = b1 * x - a1 * out + zi[s_, 1]
            zi[s_, 1] = b2 * x - a2 * out
            x = out
        sq = x * x
        run_sum += sq - ring[k % n_tau]
        ring[k % n_tau] = sq
        rms = np.sqrt(max(run_sum, 0.0) * dt)
        if rms > mtvv:
            mtvv = rms
    return mtvv, np.array([f0, f1])


def case_numba(v, theta, acc):
    u = inputs(v, theta)
    drive = modal_drive(u)
    mtvv, fmax = fused(u, drive, LAM, CM, Dy, SOS, N_TAU, DT, acc)
    return mtvv, frequency_hz(acc, dtft_numba), (fmax + STATIC_N).max()


def bridgebump(speeds, slopes, extra=()):
    exe = ROOT / "target" / "release" / "bridgebump"
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep.csv"
        args = [str(exe), "sweep", "--approach", "slab", "--slab-length", "10", "--duration", "8",
                "--speeds", ",".join(f"{v!r}" for v in speeds),
                "--slab-slopes", ",".join(f"{s!r}" for s in slopes),
                "--threads", "1", "--output", str(out), *extra]
        t0 = time.perf_counter()
        subprocess.run(args, check=True, stderr=subprocess.DEVNULL)
        el = time.perf_counter() - t0
        rows = list(csv.DictReader(out.open()))
    mtvv = {(float(r["speed_m_s"]), float(r["slab_slope"])): float(r["mtvv_m_s2"]) for r in rows}
    return el / len(rows), mtvv


def main():
    n_v = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    n_s = int(sys.argv[2]) if len(sys.argv) > 2 else 40
    speeds = [float(round(x, 6)) for x in np.linspace(10, 35, n_v)]
    slopes = [float(round(x, 7)) for x in np.linspace(0.001, 0.01, n_s)]
    grid = [(v, s) for v in speeds for s in slopes]
    bb_per_case, bb = bridgebump(speeds, slopes)
    each_per_case, each = bridgebump(speeds, slopes, ["--simulate-each"])
    agree = max(abs(bb[c] - each[c]) / each[c] for c in grid)
    sub = grid[:: max(1, len(grid) // 100)][:100]  # the Python pipelines on 100 of the cases
    t0 = time.perf_counter()
    sp = [case_scipy(v, s) for v, s in sub]
    sp_per_case = (time.perf_counter() - t0) / len(sub)
    acc = np.empty(len(T))
    case_numba(*sub[0], acc)  # compile (cached) before timing
    t0 = time.perf_counter()
    nb = [case_numba(v, s, acc) for v, s in sub]
    nb_per_case = (time.perf_counter() - t0) / len(sub)
    worst = max(max(abs(a[0] - bb[c]) / bb[c], abs(n[0] - bb[c]) / bb[c]) for c, a, n in zip(sub, sp, nb))
    print(f"one core each, Case II, 8 s at 1 ms ({len(grid)} cases for bridgebump, {len(sub)} for Python):")
    print(f"  bridgebump sweep --threads 1 (superposed rows): {bb_per_case * 1e6:8.1f} µs a case")
    print(f"  bridgebump sweep --threads 1 --simulate-each:   {each_per_case * 1e6:8.1f} µs a case"
          f"   (rows agree to {agree:.1e})")
    for name, t in (("numpy/scipy (expert)", sp_per_case), ("numba (one fused loop)", nb_per_case)):
        goal = "≥ 50×" if name.startswith("numpy") else "≥ 4×"
        print(f"  {name + ':':<47} {t * 1e6:8.1f} µs a case   ratio {t / bb_per_case:6.1f}× the sweep,"
              f" {t / each_per_case:5.1f}× a simulation each (goal {goal})")
    print(f"  largest MTVV difference to bridgebump: {worst:.2e} relative")


if __name__ == "__main__":
    main()
