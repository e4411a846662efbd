"""The same classification as `steplab sweep`, vectorised with numpy: the
baseline for the speed target in the README (python3 benches/numpy_sweep.py).

G is built the same way (the step applied to the basis vectors, on whole
arrays of Ω and δ at once), eigenvalues in closed form, three classes."""
import sys
import time

try:
    import numpy as np
except ImportError:
    sys.exit(
        "benches/numpy_sweep.py needs numpy: python3 -m venv /tmp/np && "
        "/tmp/np/bin/pip install numpy && /tmp/np/bin/python benches/numpy_sweep.py"
    )

N = 2000
TOL = 1e-12


def symplectic_euler(x, v, k, d):
    v = v + (-k * x - d * v)
    return x + v, v


def rk4(x, v, k, d):
    f = lambda x, v: (v, -k * x - d * v)
    k1 = f(x, v)
    k2 = f(x + 0.5 * k1[0], v + 0.5 * k1[1])
    k3 = f(x + 0.5 * k2[0], v + 0.5 * k2[1])
    k4 = f(x + k3[0], v + k3[1])
    return (x + (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]) / 6,
            v + (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]) / 6)


def classify(step, omega, delta):
    k, d = omega * omega, delta
    one, zero = np.ones_like(k), np.zeros_like(k)
    a, c = step(one, zero, k, d)
    b, dd = step(zero, one, k, d)
    half_tr, half_diff = 0.5 * (a + dd), 0.5 * (a - dd)
    disc = half_diff * half_diff + b * c
    root = np.sqrt(np.abs(disc))
    real = disc >= 0
    big = half_tr + np.copysign(root, half_tr)
    det = a * dd - b * c
    with np.errstate(divide="ignore", invalid="ignore"):
        small = np.where(big != 0, det / big, 0.0)
    rho = np.where(real, np.maximum(np.abs(big), np.abs(small)), np.hypot(half_tr, root))
    unstable = ~(rho <= 1 + TOL)
    monotone = real & (big >= -TOL) & (small >= -TOL)
    return np.where(unstable, 0, np.where(monotone, 2, 1))


def main():
    w = np.linspace(0, 4, N)
    omega, delta = np.meshgrid(w, w)
    print(f"numpy {np.__version__}, grid {N}x{N}, million points per second")
    for name, step in [("symplectic-euler", symplectic_euler), ("rk4", rk4)]:
        times = []
        for _ in range(5):
            t = time.perf_counter()
            counts = np.bincount(classify(step, omega, delta).ravel(), minlength=3)
            times.append(time.perf_counter() - t)
        times.sort()
        print(f"{name:<20} {N * N / times[2] / 1e6:8.1f}   counts {counts.tolist()}")


if __name__ == "__main__":
    main()
