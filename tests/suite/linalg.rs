//! The dense linear algebra (`steplab::linalg`) against what is known
//! without it: orthogonal similarity keeps a spectrum, and a normal
//! matrix's eigenvalues move by no more than the perturbation (Bauer–Fike),
//! so `Q·B·Qᵀ` with `B` block diagonal must give `B`'s eigenvalues to a few
//! ε·‖B‖; a triangular matrix's eigenvalues are its diagonal; the cyclic
//! permutation's are the roots of unity (and stall the standard shifts);
//! the eigenvalues sum to the trace. LU against systems with known
//! solutions, one that fails without pivoting among them.

use num_complex::Complex64;
use steplab::linalg::{Lu, Matrix, eigenvalues};

/// A deterministic sequence in [−1, 1) (a 64-bit LCG's top bits).
struct Sequence(u64);

impl Sequence {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn product(a: &Matrix, b: &Matrix) -> Matrix {
    Matrix::from_fn(a.nrows(), b.ncols(), |i, j| {
        (0..a.ncols()).map(|k| a[(i, k)] * b[(k, j)]).sum()
    })
}

/// A product of plane rotations through every pair of coordinates: orthogonal
/// and dense.
fn orthogonal(n: usize, seq: &mut Sequence) -> Matrix {
    let mut q = Matrix::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 });
    for p in 0..n {
        for r in p + 1..n {
            let angle = std::f64::consts::PI * seq.next();
            let (s, c) = angle.sin_cos();
            for k in 0..n {
                let (a, b) = (q[(k, p)], q[(k, r)]);
                q[(k, p)] = c * a - s * b;
                q[(k, r)] = s * a + c * b;
            }
        }
    }
    q
}

/// Every expected eigenvalue has its own found one within `tol`.
fn assert_same_spectrum(found: &[Complex64], expected: &[Complex64], tol: f64, what: &str) {
    assert_eq!(found.len(), expected.len(), "{what}");
    let mut taken = vec![false; found.len()];
    for e in expected {
        let (k, d) = found
            .iter()
            .enumerate()
            .filter(|(k, _)| !taken[*k])
            .map(|(k, f)| (k, (f - e).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d <= tol,
            "{what}: {e} is {d:e} from the nearest eigenvalue found, {found:?}"
        );
        taken[k] = true;
    }
}

#[test]
fn an_orthogonal_similarity_of_a_block_diagonal_matrix_keeps_its_spectrum() {
    let mut seq = Sequence(7);
    for n in 3..=16 {
        // Complex pairs a ± ib from 2×2 blocks [[a, b], [−b, a]], and a real
        // root for an odd size; one pair on the unit circle, one real root 0.
        let mut b = Matrix::zeros(n, n);
        let mut expected = Vec::new();
        let mut i = 0;
        while i + 1 < n {
            let (re, im) = if i == 0 {
                (0.6, 0.8)
            } else {
                (2.0 * seq.next(), 0.1 + seq.next().abs())
            };
            b[(i, i)] = re;
            b[(i + 1, i + 1)] = re;
            b[(i, i + 1)] = im;
            b[(i + 1, i)] = -im;
            expected.extend([Complex64::new(re, im), Complex64::new(re, -im)]);
            i += 2;
        }
        if i < n {
            expected.push(Complex64::new(0.0, 0.0));
        }
        let q = orthogonal(n, &mut seq);
        let qt = Matrix::from_fn(n, n, |i, j| q[(j, i)]);
        let a = product(&product(&q, &b), &qt);
        let found = eigenvalues(&a).unwrap();
        assert_same_spectrum(
            &found,
            &expected,
            64.0 * n as f64 * f64::EPSILON,
            &format!("n = {n}"),
        );
        // On the unit circle to round-off.
        let rho = found.iter().fold(0.0_f64, |r, l| r.max(l.norm()));
        assert!(rho >= 1.0 - 1e-13 && rho <= 2.0_f64.hypot(1.1) + 1e-13);
    }
}

#[test]
fn a_triangular_matrix_has_its_diagonal_for_eigenvalues_exactly() {
    let mut seq = Sequence(11);
    for n in 1..=9 {
        let diagonal: Vec<f64> = (0..n).map(|_| 10.0 * seq.next()).collect();
        let a = Matrix::from_fn(n, n, |i, j| match i.cmp(&j) {
            std::cmp::Ordering::Equal => diagonal[i],
            std::cmp::Ordering::Less => seq.next(),
            std::cmp::Ordering::Greater => 0.0,
        });
        let found = eigenvalues(&a).unwrap();
        let expected: Vec<Complex64> = diagonal.iter().map(|&d| Complex64::new(d, 0.0)).collect();
        assert_same_spectrum(&found, &expected, 0.0, &format!("n = {n}"));
    }
}

#[test]
fn the_cyclic_permutation_has_the_roots_of_unity_for_eigenvalues() {
    // The standard Francis shifts of a cyclic permutation are zero and leave
    // it unchanged: only the exceptional shifts make it converge.
    for n in 3..=12 {
        let p = Matrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
        let expected: Vec<Complex64> = (0..n)
            .map(|k| Complex64::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64))
            .collect();
        let found = eigenvalues(&p).unwrap();
        assert_same_spectrum(&found, &expected, 1e-13, &format!("n = {n}"));
    }
}

#[test]
fn the_eigenvalues_of_a_general_matrix_sum_to_its_trace_and_multiply_to_its_determinant() {
    let mut seq = Sequence(3);
    for n in 2..=12 {
        let a = Matrix::from_fn(n, n, |_, _| seq.next());
        let found = eigenvalues(&a).unwrap();
        let trace: f64 = (0..n).map(|i| a[(i, i)]).sum();
        let sum: Complex64 = found.iter().sum();
        assert!((sum.re - trace).abs() < 1e-13 * n as f64 && sum.im.abs() < 1e-13 * n as f64);
        // det by Gaussian elimination with partial pivoting, written out here.
        let mut m: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)]).collect())
            .collect();
        let mut det = 1.0;
        for k in 0..n {
            let p = (k..n)
                .max_by(|&x, &y| m[x][k].abs().total_cmp(&m[y][k].abs()))
                .unwrap();
            if p != k {
                m.swap(p, k);
                det = -det;
            }
            det *= m[k][k];
            let pivot_row = m[k].clone();
            for row in m.iter_mut().skip(k + 1) {
                let l = row[k] / pivot_row[k];
                for (e, p) in row[k..].iter_mut().zip(&pivot_row[k..]) {
                    *e -= l * p;
                }
            }
        }
        let prod: Complex64 = found.iter().product();
        assert!(
            (prod.re - det).abs() < 1e-12 && prod.im.abs() < 1e-12,
            "n = {n}: {prod} vs {det}"
        );
        // Non-real eigenvalues of a real matrix come in conjugate pairs.
        for l in &found {
            assert!(
                found.iter().any(|m| (m - l.conj()).norm() < 1e-12),
                "n = {n}: {l}"
            );
        }
    }
}

#[test]
fn a_matrix_with_an_entry_that_is_not_finite_has_no_eigenvalues() {
    for bad in [f64::NAN, f64::INFINITY] {
        let a = Matrix::from_fn(3, 3, |i, j| if (i, j) == (1, 2) { bad } else { 1.0 });
        assert!(eigenvalues(&a).is_err());
    }
}

#[test]
fn lu_solves_a_system_that_needs_pivoting() {
    // [[ε, 1], [1, 1]]·x = (1, 2) has x = (1/(1 − ε), (1 − 2ε)/(1 − ε)) ≈ (1, 1).
    // Without a row exchange the multiplier 1/ε swamps the second row and
    // gives x₀ = 0.
    let eps = 1e-20;
    let a = Matrix::from_fn(2, 2, |i, j| if (i, j) == (0, 0) { eps } else { 1.0 });
    let mut b = [1.0, 2.0];
    Lu::new(a).solve_in_place(&mut b);
    assert!(
        (b[0] - 1.0).abs() < 1e-15 && (b[1] - 1.0).abs() < 1e-15,
        "{b:?}"
    );
}

#[test]
fn lu_solves_general_systems_to_round_off_and_a_singular_one_to_no_finite_answer() {
    let mut seq = Sequence(5);
    for n in 1..=20 {
        // Diagonally dominant: well conditioned, so the solution is accurate.
        let a = Matrix::from_fn(n, n, |i, j| {
            seq.next() + if i == j { n as f64 } else { 0.0 }
        });
        let x: Vec<f64> = (0..n).map(|_| seq.next()).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum())
            .collect();
        Lu::new(a).solve_in_place(&mut b);
        for (got, want) in b.iter().zip(&x) {
            assert!((got - want).abs() < 1e-14, "n = {n}: {got} vs {want}");
        }
    }
    let singular = Matrix::from_fn(3, 3, |i, j| (i + j) as f64);
    let mut b = [1.0, 0.0, 0.0];
    Lu::new(singular).solve_in_place(&mut b);
    assert!(b.iter().any(|e| !e.is_finite()), "{b:?}");
}

#[test]
fn scaling_by_a_power_of_two_scales_the_eigenvalues_exactly_across_the_range() {
    // (2^k·A) has the eigenvalues 2^k·λ: the computation must not depend on
    // the scale, even where products of entries would overflow or underflow.
    let mut seq = Sequence(13);
    let random = Matrix::from_fn(5, 5, |_, _| seq.next());
    let reflection = Matrix::from_fn(2, 2, |i, j| if (i, j) == (1, 1) { -1.0 } else { 1.0 });
    let rotation = Matrix::from_fn(2, 2, |i, j| if (i, j) == (1, 0) { -1.0 } else { 1.0 });
    let scaled =
        |a: &Matrix, k: i32| Matrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * 2f64.powi(k));
    for a in [&random, &reflection, &rotation] {
        let mut reference = eigenvalues(a).unwrap();
        let key = |x: &Complex64, y: &Complex64| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im));
        reference.sort_by(key);
        for k in [-1000, -600, -160, 155, 600, 1000] {
            let mut found = eigenvalues(&scaled(a, k)).unwrap();
            found.sort_by(key);
            let expected: Vec<Complex64> = reference.iter().map(|l| l * 2f64.powi(k)).collect();
            assert_eq!(found, expected, "2^{k}·A");
        }
    }
    // A matrix of subnormals: 2^−1064·[[2, 1], [1, 2]] has the eigenvalues
    // 3·2^−1064 and 2^−1064, exactly representable.
    let tiny = 2f64.powi(-1064);
    let sub = Matrix::from_fn(2, 2, |i, j| if i == j { 2.0 * tiny } else { tiny });
    let mut l = eigenvalues(&sub).unwrap();
    l.sort_by(|x, y| x.re.total_cmp(&y.re));
    assert_eq!(
        l,
        [Complex64::new(tiny, 0.0), Complex64::new(3.0 * tiny, 0.0)]
    );
    // And the values themselves: ±√2 and 1 ± i, at 2^±1000.
    for k in [-1000, 1000] {
        let s = 2f64.powi(k);
        let mut r = eigenvalues(&scaled(&reflection, k)).unwrap();
        r.sort_by(|x, y| x.re.total_cmp(&y.re));
        assert!(
            (r[0].re / s + 2f64.sqrt()).abs() < 4e-16 && (r[1].re / s - 2f64.sqrt()).abs() < 4e-16
        );
        for l in eigenvalues(&scaled(&rotation, k)).unwrap() {
            assert!(
                (l.re / s - 1.0).abs() < 4e-16 && (l.im.abs() / s - 1.0).abs() < 4e-16,
                "{l}"
            );
        }
    }
}

#[test]
fn nearly_repeated_and_repeated_eigenvalues_converge() {
    // Day's matrix: det(λI − A) = λ⁴ + (η² − 2)λ² + 1, so λ² = μ with
    // μ = (2 − η² ± iη·√(4 − η²))/2: pairs η apart near ±1 for small η
    // (well conditioned: A departs from normal by O(η) too), a defective
    // double ±i at η = 2, where round-off moves them by √ε.
    for eta in [1e-12, 1e-8, 5e-6, 0.5, 2.0] {
        let a = Matrix::from_fn(4, 4, |i, j| match (i, j) {
            (0, 1) | (1, 0) | (2, 3) | (3, 2) => 1.0,
            (1, 2) => eta,
            (2, 1) => -eta,
            _ => 0.0,
        });
        let half = Complex64::new(
            0.5 * (2.0 - eta * eta),
            0.5 * eta * (4.0 - eta * eta).max(0.0).sqrt(),
        );
        let expected: Vec<Complex64> = [half, half.conj()]
            .iter()
            .flat_map(|mu| [mu.sqrt(), -mu.sqrt()])
            .collect();
        let tol = if eta == 2.0 {
            4.0 * f64::EPSILON.sqrt()
        } else {
            64.0 * f64::EPSILON
        };
        let found = eigenvalues(&a).unwrap_or_else(|e| panic!("η = {eta}: {e}"));
        assert_same_spectrum(&found, &expected, tol, &format!("η = {eta}"));
    }
}
