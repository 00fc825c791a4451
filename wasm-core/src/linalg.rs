//! Small dense linear algebra in f64: LU with partial pivoting (the RBF system with
//! per-anchor sigmas is not symmetric), a condition estimate, and least squares.
//! Sizes are at most `MAX_RBF_ANCHORS` (1000), so plain O(n³) loops are enough.

/// Row-major square matrix.
#[derive(Clone, Debug)]
pub struct Mat {
    pub n: usize,
    pub a: Vec<f64>,
}

impl Mat {
    pub fn zeros(n: usize) -> Self {
        Mat { n, a: vec![0.0; n * n] }
    }
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.a[i * self.n + j] = v;
    }
    #[cfg(test)]
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n).map(|i| (0..self.n).map(|j| self.at(i, j) * x[j]).sum()).collect()
    }
}

/// LU factorisation with partial pivoting of a square matrix (row-major).
pub struct Lu {
    n: usize,
    lu: Vec<f64>,
    perm: Vec<usize>,
}

impl Lu {
    /// None if a pivot is (numerically) zero.
    pub fn factor(m: &Mat) -> Option<Lu> {
        let n = m.n;
        let mut a = m.a.clone();
        let mut perm: Vec<usize> = (0..n).collect();
        let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
        for c in 0..n {
            let p = (c..n).max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))?;
            let piv = a[p * n + c];
            if !piv.is_finite() || piv.abs() <= 1e-14 * scale {
                return None;
            }
            if p != c {
                for k in 0..n {
                    a.swap(p * n + k, c * n + k);
                }
                perm.swap(p, c);
            }
            let (top, rest) = a.split_at_mut((c + 1) * n);
            let prow = &top[c * n..c * n + n];
            for r in 0..n - c - 1 {
                let row = &mut rest[r * n..r * n + n];
                let f = row[c] / prow[c];
                row[c] = f;
                if f != 0.0 {
                    for k in c + 1..n {
                        row[k] -= f * prow[k];
                    }
                }
            }
        }
        Some(Lu { n, lu: a, perm })
    }

    /// Solve A x = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let a = &self.lu;
        let mut x: Vec<f64> = self.perm.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let mut s = x[i];
            for k in 0..i {
                s -= a[i * n + k] * x[k];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in i + 1..n {
                s -= a[i * n + k] * x[k];
            }
            x[i] = s / a[i * n + i];
        }
        x
    }

    /// Solve Aᵀ x = b.
    #[cfg(test)]
    pub fn solve_transposed(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let a = &self.lu;
        // Aᵀ = Uᵀ Lᵀ P: solve Uᵀ z = b, then Lᵀ y = z, then x = Pᵀ y.
        let mut z = b.to_vec();
        for i in 0..n {
            let mut s = z[i];
            for k in 0..i {
                s -= a[k * n + i] * z[k];
            }
            z[i] = s / a[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = z[i];
            for k in i + 1..n {
                s -= a[k * n + i] * z[k];
            }
            z[i] = s;
        }
        let mut x = vec![0.0; n];
        for (i, &p) in self.perm.iter().enumerate() {
            x[p] = z[i];
        }
        x
    }
}

/// Where [`condition_from`] starts its two iterations, and where it leaves them: the
/// vectors the last estimate converged to. A drag's next system is close to its last, so
/// from there each iteration settles in two or three steps instead of ten or more (the
/// estimate was most of an RBF fit: 0.27 of 0.60 ms at 80 anchors, every frame and band).
/// A default one starts cold.
#[derive(Clone, Debug, Default)]
pub struct ConditionStart {
    top: Vec<f64>,
    bottom: Vec<f64>,
}

/// 2-norm condition number estimate: power iteration on AᵀA for the largest singular
/// value, inverse iteration (through the LU factors) for the smallest, each started where
/// `start` says (and left there for the next estimate).
///
/// An estimate (to 0.1 %), so its sums need not run in one order: each is four running
/// sums (`dot`) and the triangular solves go column by column (`axpy`), which lets the
/// processor overlap them. (Summed one term after another, every addition waited for the
/// one before: 0.29 ms of an RBF fit's 0.47 at 80 anchors, every frame and every band.)
pub fn condition_from(m: &Mat, lu: &Lu, start: &mut ConditionStart) -> f64 {
    let n = m.n;
    if n == 0 {
        return 1.0;
    }
    let mt = {
        let mut t = Mat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                t.set(j, i, m.at(i, j));
            }
        }
        t
    };
    let mul = |a: &Mat, x: &[f64]| -> Vec<f64> { a.a.chunks_exact(n).map(|row| dot(row, x)).collect() };
    let cold: Vec<f64> = (0..n).map(|i| 1.0 + 0.01 * (i % 7) as f64).collect();
    let norm = |v: &[f64]| dot(v, v).sqrt();
    // The last estimate's vector (unit length) with a hundredth of the cold start added, so
    // no direction is missing from it whatever the last system was.
    let from = |last: &[f64]| -> Vec<f64> {
        if last.len() != n {
            return cold.clone();
        }
        let k = 0.01 / norm(&cold);
        last.iter().zip(&cold).map(|(l, c)| l + k * c).collect()
    };
    let mut v = from(&start.top);
    let mut smax2 = 0.0;
    for _ in 0..30 {
        let w = mul(&mt, &mul(m, &v));
        let nw = norm(&w);
        if nw == 0.0 || !nw.is_finite() {
            break;
        }
        let prev = smax2;
        smax2 = nw / norm(&v);
        v = w.iter().map(|x| x / nw).collect();
        // An estimate for thresholds that are decades apart: 0.1 % is plenty.
        if (smax2 - prev).abs() <= 1e-3 * smax2 {
            break;
        }
    }
    start.top = v;
    let mut v = from(&start.bottom);
    let mut inv_smin2 = 0.0;
    for _ in 0..30 {
        let w = lu.solve_columns(lu.solve_transposed_columns(v.clone()));
        let nw = norm(&w);
        if !nw.is_finite() || nw == 0.0 {
            start.bottom.clear();
            return f64::INFINITY;
        }
        let prev = inv_smin2;
        inv_smin2 = nw / norm(&v);
        v = w.iter().map(|x| x / nw).collect();
        if (inv_smin2 - prev).abs() <= 1e-3 * inv_smin2 {
            break;
        }
    }
    start.bottom = v;
    (smax2 * inv_smin2).sqrt()
}

/// Σ a·b as four running sums (independent additions the processor overlaps).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (mut s, n) = ([0.0f64; 4], a.len().min(b.len()));
    let (a4, b4) = (a[..n].chunks_exact(4), b[..n].chunks_exact(4));
    let (ra, rb) = (a4.remainder(), b4.remainder());
    for (x, y) in a4.zip(b4) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// y −= f · x, element by element (no sum: the compiler vectorises it).
fn axpy(y: &mut [f64], f: f64, x: &[f64]) {
    for (a, b) in y.iter_mut().zip(x) {
        *a -= f * b;
    }
}

impl Lu {
    /// `solve`, with its sums in another order (`condition`'s estimate; the weights use
    /// `solve`): the forward pass as dot products, the backward one column by column.
    fn solve_columns(&self, b: Vec<f64>) -> Vec<f64> {
        let n = self.n;
        let a = &self.lu;
        let mut x: Vec<f64> = self.perm.iter().map(|&p| b[p]).collect();
        for i in 1..n {
            x[i] -= dot(&a[i * n..i * n + i], &x[..i]);
        }
        for i in (0..n).rev() {
            x[i] = (x[i] - dot(&a[i * n + i + 1..i * n + n], &x[i + 1..])) / a[i * n + i];
        }
        x
    }

    /// `solve_transposed`, column by column: each solved unknown taken out of the rest at
    /// once (rows of the factors, contiguous), not each unknown's sum down a column.
    fn solve_transposed_columns(&self, mut z: Vec<f64>) -> Vec<f64> {
        let n = self.n;
        let a = &self.lu;
        // Uᵀ z = b: z[k] is final once divided; the rows below lose its share.
        for k in 0..n {
            z[k] /= a[k * n + k];
            let (head, tail) = z.split_at_mut(k + 1);
            axpy(tail, head[k], &a[k * n + k + 1..k * n + n]);
        }
        // Lᵀ y = z (unit diagonal), from the last unknown up.
        for k in (0..n).rev() {
            let (head, tail) = z.split_at_mut(k);
            axpy(head, tail[0], &a[k * n..k * n + k]);
        }
        let mut x = vec![0.0; n];
        for (i, &p) in self.perm.iter().enumerate() {
            x[p] = z[i];
        }
        x
    }
}

/// Solve A x = b (A row-major n×n). None if singular.
pub fn lu_solve(a: Vec<f64>, b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    let lu = Lu::factor(&Mat { n, a })?;
    let x = lu.solve(&b);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Least squares: minimise |X c − y|² for an m×k design matrix (row-major), by the
/// normal equations (callers normalise coordinates first, so k ≤ 9 stays well-conditioned).
pub fn least_squares(x: &[f64], y: &[f64], k: usize) -> Option<Vec<f64>> {
    let m = y.len();
    let mut ata = vec![0.0; k * k];
    let mut aty = vec![0.0; k];
    for r in 0..m {
        let row = &x[r * k..r * k + k];
        for i in 0..k {
            aty[i] += row[i] * y[r];
            for j in 0..k {
                ata[i * k + j] += row[i] * row[j];
            }
        }
    }
    lu_solve(ata, aty, k)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The estimate from a cold start.
    fn condition(m: &Mat, lu: &Lu) -> f64 {
        condition_from(m, lu, &mut ConditionStart::default())
    }

    #[test]
    fn lu_solves_both_ways_and_estimates_condition() {
        let m = Mat { n: 3, a: vec![4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0] };
        let lu = Lu::factor(&m).unwrap();
        let x = lu.solve(&[1.0, 2.0, 3.0]);
        for (u, v) in m.mul_vec(&x).iter().zip([1.0, 2.0, 3.0]) {
            assert!((u - v).abs() < 1e-12);
        }
        let n = Mat { n: 2, a: vec![1.0, 2.0, 0.0, 3.0] };
        let lun = Lu::factor(&n).unwrap();
        let y = lun.solve_transposed(&[1.0, 8.0]); // Nᵀ = [[1,0],[2,3]]
        assert!((y[0] - 1.0).abs() < 1e-12 && (y[1] - 2.0).abs() < 1e-12);
        // Symmetric: eigenvalues 1.2679, 3, 4.7321 → condition 3.732.
        assert!((condition(&m, &lu) - 3.7320508).abs() < 1e-4);
        assert!(Lu::factor(&Mat { n: 2, a: vec![1.0, 1.0, 1.0, 1.0] }).is_none());
    }

    #[test]
    fn an_estimate_started_where_another_ended_gives_its_own_systems_condition() {
        // Started from a system whose largest and smallest directions are the other way
        // round (the worst start there is), it still finds this one's: 40 / 0.5.
        let diag = |d: &[f64]| {
            let n = d.len();
            Mat { n, a: (0..n * n).map(|k| if k % (n + 1) == 0 { d[k / n] } else { 0.0 }).collect() }
        };
        let (a, b) = (diag(&[40.0, 1.0, 1.0, 1.0, 0.5]), diag(&[0.5, 1.0, 1.0, 1.0, 40.0]));
        let mut start = ConditionStart::default();
        let ca = condition_from(&a, &Lu::factor(&a).unwrap(), &mut start);
        assert!((ca - 80.0).abs() < 0.08, "{ca}");
        let cb = condition_from(&b, &Lu::factor(&b).unwrap(), &mut start);
        assert!((cb - 80.0).abs() < 0.08, "{cb}");
        // And from its own last vectors, the same as from the cold start.
        let again = condition_from(&b, &Lu::factor(&b).unwrap(), &mut start);
        assert!((again - condition(&b, &Lu::factor(&b).unwrap())).abs() < 0.08, "{again}");
        // A start of another size is not used.
        let c = diag(&[2.0, 1.0]);
        assert!((condition_from(&c, &Lu::factor(&c).unwrap(), &mut start) - 2.0).abs() < 2e-3);
    }

    #[test]
    fn the_estimates_solves_are_the_solves() {
        // A non-symmetric 11×11 system that needs pivoting (11: the four-wide sums' tails).
        let n = 11;
        let mut seed = 3u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let m = Mat { n, a: (0..n * n).map(|k| rnd() + if k % (n + 1) == 0 { 0.3 } else { 0.0 }).collect() };
        let lu = Lu::factor(&m).unwrap();
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        for (u, v) in lu.solve_columns(b.clone()).iter().zip(lu.solve(&b)) {
            assert!((u - v).abs() < 1e-9 * v.abs().max(1.0), "{u} against {v}");
        }
        for (u, v) in lu.solve_transposed_columns(b.clone()).iter().zip(lu.solve_transposed(&b)) {
            assert!((u - v).abs() < 1e-9 * v.abs().max(1.0), "{u} against {v}");
        }
        // A permuted diagonal: singular values 1 … 40, condition 40.
        let mut d = Mat::zeros(4);
        for (i, (j, v)) in [(2, 40.0), (0, 1.0), (3, 7.0), (1, 3.0)].into_iter().enumerate() {
            d.set(i, j, v);
        }
        let lud = Lu::factor(&d).unwrap();
        assert!((condition(&d, &lud) - 40.0).abs() < 0.04, "{}", condition(&d, &lud));
    }

    #[test]
    fn lu_detects_singular() {
        assert!(lu_solve(vec![1.0, 2.0, 2.0, 4.0], vec![1.0, 2.0], 2).is_none());
        let x = lu_solve(vec![0.0, 1.0, 1.0, 0.0], vec![2.0, 3.0], 2).unwrap();
        assert_eq!(x, vec![3.0, 2.0]);
    }
}
