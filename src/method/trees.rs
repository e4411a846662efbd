//! Order conditions generated from trees: Butcher's rooted trees for
//! Runge–Kutta methods, the special Nyström trees for Runge–Kutta–Nyström
//! methods on `x'' = f(x)`, and through them splitting methods.
//!
//! Everything here takes plain slices of `f64` and knows nothing of the rest
//! of steplab.
//!
//! # Rooted trees
//!
//! A rooted tree `t` is the single vertex `τ` or `[t₁, …, t_m]`, a root with
//! the subtrees `t₁ … t_m` (a multiset) as children. Its order `|t|` counts
//! the vertices; its density and symmetry are
//!
//! ```text
//! γ(τ) = 1,   γ(t) = |t|·γ(t₁)⋯γ(t_m)
//! σ(τ) = 1,   σ(t) = Π_u k_u!·σ(u)^{k_u}   (u over the distinct children, k_u times each)
//! ```
//!
//! (Butcher 2016, *Numerical Methods for Ordinary Differential Equations*,
//! §§30–31; Hairer–Nørsett–Wanner I, §II.2). The trees are generated
//! canonically, each once: a tree of order `n ≥ 2` is `r ∘ u`, the tree `r`
//! with `u` grafted onto its root, where `u` is its smallest child in the
//! generation order and `r` the rest; `r ∘ u` is generated only when every
//! child of `r` comes no earlier than `u`. Then `γ(r ∘ u) = |r ∘ u|·(γ(r)/|r|)·γ(u)`
//! and `σ(r ∘ u) = σ(r)·σ(u)·k`, `k` the multiplicity of `u` among the
//! children of `r ∘ u`. The counts per order are OEIS A000081.
//!
//! # Elementary weights and order
//!
//! For a tableau `(A, b, c)` with `c = A𝟙`, the stage vectors are
//!
//! ```text
//! Φ_i(τ) = 1,   Φ_i([t₁, …, t_m]) = Π_k (A·Φ(t_k))_i   (with A·Φ(τ) = c)
//! ```
//!
//! and the elementary weight is `Φ(t) = Σ_i b_i·Φ_i(t)`. Each vector is the
//! previous one times one more child, `Φ_i(r ∘ u) = Φ_i(r)·(A·Φ(u))_i`, so
//! every tree costs one product with `A`, whatever its shape. The method has
//! order `p` when `Φ(t) = 1/γ(t)` for every `|t| ≤ p` (Butcher 2016, §31;
//! Hairer–Nørsett–Wanner I, Theorem II.2.13).
//!
//! **Tolerance.** Each coefficient is taken as known to the relative
//! precision `η` = [`COEFFICIENT_PRECISION`] (a tableau typed to about 12
//! significant digits or more, or computed in floating point). `Φ(t)` is a sum
//! of products of `|t|` coefficients (one weight, one `a_ij` or `c_j` per
//! edge), so relative errors `η` in each move it by at most `|t|·η·Φ̄(t)` to
//! first order, `Φ̄(t)` being the weight of `|A|, |b|, |c|`; the round-off in
//! evaluating `Φ(t)` is bounded by the same `Φ̄(t)` times `(|t| + s)·ε`, far
//! below. A condition holds when
//!
//! ```text
//! |Φ(t) − 1/γ(t)| ≤ |t|·η·Φ̄(t)
//! ```
//!
//! so tableaux with large coefficients and cancellation get a wider, honest
//! margin, and a tableau of modest coefficients is held to about `10⁻¹²`.
//!
//! **Error coefficients** follow nodepy (`RungeKuttaMethod.error_coefficient`
//! and `error_metrics`, after Kennedy, Carpenter and Lewis 2000): the local
//! error is `Σ_t h^{|t|}·τ(t)·F(t)` with
//! `τ(t) = (Φ(t) − 1/γ(t))/σ(t)`, and `A^{(q)} = ‖τ^{(q)}‖₂` over the trees
//! of order `q`; for a method of order `p`, `A^{(p+1)}` is the principal
//! error coefficient.
//!
//! # Nyström trees
//!
//! A Runge–Kutta–Nyström method for `x'' = f(x)` (nodes `c`, coupling `Ā`,
//! position weights `b̄`, velocity weights `b`) takes
//!
//! ```text
//! X_i = x + c_i·h·v + h²·Σ_j ā_ij·f(X_j)
//! x₊ = x + h·v + h²·Σ_i b̄_i·f(X_i),   v₊ = v + h·Σ_i b_i·f(X_i).
//! ```
//!
//! Written as the first-order system `x' = v, v' = f(x)`, its trees are
//! bicoloured: a fat vertex is `f` (the `v` equation), a meagre one is `v`
//! (the `x` equation). Since `x' = v` is linear in `v`, a meagre vertex has at
//! most one child, and it is fat; a fat vertex has only meagre children
//! (`f` depends on `x` alone). These are the special Nyström trees
//! (Hairer–Nørsett–Wanner I, §II.14, the SN-trees). A fat-rooted tree `t`
//! gives a velocity condition, of order `|t|`; the meagre root above it,
//! a position condition of order `|t| + 1`:
//!
//! ```text
//! Σ_i b_i·Ψ_i(t) = 1/γ(t),   Σ_i b̄_i·Ψ_i(t) = 1/((|t| + 1)·γ(t))
//! ```
//!
//! with `γ` the density of the tree as a plain rooted tree and the stage
//! vectors `Ψ_i(t) = Π` over the meagre children of the root: `c_i` for a
//! meagre leaf, `(Ā·Ψ(u))_i` for a meagre vertex above the fat subtree `u`
//! (`Ā` takes the part of `A·Â`, the partitioned method's two tableaux along
//! the edges fat → meagre → fat). The
//! position condition of order 1 (`x₊ = x + h·v + …`) is built into the method.
//! The generation and the tolerance are those of the rooted trees, a child of
//! the root being a meagre leaf or a meagre vertex over a fat tree.
//!
//! # Splittings
//!
//! A splitting of drifts `x ← x + a_k·h·v` and kicks `v ← v + b_k·h·f(x)`
//! (`k = 1…s`) is, on `x'' = f(x)`, the explicit Runge–Kutta–Nyström method
//! whose stage `k` is the `k`-th kick: with `C_k = a_1 + … + a_k`,
//!
//! ```text
//! c_k = C_k,   ā_kj = b_j·(C_k − C_j) (j < k),   b̄_k = b_k·(1 − C_k),   b_k = b_k
//! ```
//!
//! (the position before kick `k` is `x + h·Σ_{m≤k} a_m·v_{m−1}`, `v_{m−1}` the
//! velocity after kick `m − 1`). Its order conditions are therefore those of
//! the partitioned Runge–Kutta method the splitting is — each drift an
//! explicit Euler step of `x' = v`, each kick one of `v' = f(x)` — restricted
//! to the bicoloured trees whose elementary differentials do not vanish when
//! the `x` equation is `x' = v` (Hairer–Lubich–Wanner, *Geometric Numerical
//! Integration*, §III.2–III.3): exactly the Nyström trees above. The order is
//! that of the separable problem `x'' = f(x)` the methods are designed for;
//! with a velocity-dependent force no such order is claimed here.

use std::fmt;
use std::sync::OnceLock;

/// The highest order whose conditions are generated: trees up to this order
/// (53 272 rooted trees) are checked.
pub const MAX_ORDER: u32 = 14;

/// The relative precision `η` to which coefficients are taken as known: a
/// condition on a tree `t` holds when `|Φ(t) − 1/γ(t)| ≤ |t|·η·Φ̄(t)` (see the
/// module docs).
pub const COEFFICIENT_PRECISION: f64 = 1e-12;

/// No child: the single-vertex tree's "smallest child".
const NO_CHILD: usize = usize::MAX;

/// A tree of the generation: `τ`, or `rest ∘ first`.
#[derive(Clone, Copy, Debug)]
struct Node {
    order: u32,
    /// `(rest, first)`: the tree `rest` with the child kind `first` grafted
    /// onto its root; `None` for the single vertex.
    graft: Option<(usize, usize)>,
    /// The smallest child kind of the root ([`NO_CHILD`] for `τ`) and how
    /// often it occurs.
    min_kind: usize,
    min_multiplicity: u32,
    density: u64,
    symmetry: u64,
}

/// What can hang from a root: a leaf (kind 0), or a subtree (above a meagre
/// vertex, for Nyström trees).
#[derive(Clone, Copy, Debug)]
struct Kind {
    order: u32,
    density: u64,
    symmetry: u64,
}

/// All trees up to an order, and the kinds of child built from them.
///
/// Rooted trees: kind 0 is the leaf `τ`, kind `k ≥ 1` the tree `k` (so kind
/// and tree indices agree). Nyström trees (`meagre`): kind 0 is the meagre
/// leaf, kind `k + 1` the meagre vertex above the fat tree `k`.
#[derive(Debug)]
struct Forest {
    nodes: Vec<Node>,
    /// `starts[n − 1]..starts[n]` are the trees of order `n`.
    starts: Vec<usize>,
    kinds: Vec<Kind>,
    meagre: bool,
}

impl Forest {
    fn generate(max_order: u32, meagre: bool) -> Forest {
        let leaf = Kind {
            order: 1,
            density: 1,
            symmetry: 1,
        };
        let tau = Node {
            order: 1,
            graft: None,
            min_kind: NO_CHILD,
            min_multiplicity: 0,
            density: 1,
            symmetry: 1,
        };
        let mut forest = Forest {
            nodes: vec![tau],
            starts: vec![0, 1],
            kinds: vec![leaf],
            meagre,
        };
        forest.add_kinds(1);
        for n in 2..=max_order {
            for (f, kind) in forest.kinds.clone().into_iter().enumerate() {
                // Kinds are created in order of their order.
                if kind.order >= n {
                    break;
                }
                for r in forest.range(n - kind.order) {
                    let rest = forest.nodes[r];
                    if rest.min_kind < f {
                        continue;
                    }
                    let multiplicity = if rest.min_kind == f {
                        rest.min_multiplicity + 1
                    } else {
                        1
                    };
                    let children = rest.density / u64::from(rest.order) * kind.density;
                    forest.nodes.push(Node {
                        order: n,
                        graft: Some((r, f)),
                        min_kind: f,
                        min_multiplicity: multiplicity,
                        density: u64::from(n) * children,
                        symmetry: rest.symmetry * kind.symmetry * u64::from(multiplicity),
                    });
                }
            }
            forest.starts.push(forest.nodes.len());
            forest.add_kinds(n);
        }
        forest
    }

    /// The kinds of child made from the trees of order `n`.
    fn add_kinds(&mut self, n: u32) {
        for t in self.range(n) {
            let node = self.nodes[t];
            let kind = match (self.meagre, t) {
                // τ as a child is the leaf, kind 0.
                (false, 0) => continue,
                (false, _) => Kind {
                    order: node.order,
                    density: node.density,
                    symmetry: node.symmetry,
                },
                (true, _) => Kind {
                    order: node.order + 1,
                    density: u64::from(node.order + 1) * node.density,
                    symmetry: node.symmetry,
                },
            };
            self.kinds.push(kind);
        }
    }

    /// The indices of the trees of order `n`.
    fn range(&self, n: u32) -> std::ops::Range<usize> {
        let n = n as usize;
        self.starts[n - 1]..self.starts[n]
    }

    /// The tree a kind of child hangs (`None` for the leaf).
    fn kind_tree(&self, kind: usize) -> Option<usize> {
        match (self.meagre, kind) {
            (_, 0) => None,
            (false, k) => Some(k),
            (true, k) => Some(k - 1),
        }
    }

    /// The children of tree `t`'s root, as kinds, smallest last.
    fn children(&self, mut t: usize) -> Vec<usize> {
        let mut kinds = Vec::new();
        while let Some((rest, first)) = self.nodes[t].graft {
            kinds.push(first);
            t = rest;
        }
        kinds
    }
}

/// Orders up to which a small forest serves: most tableaux fail an order
/// condition by then, and their check need not wait for the full generation.
const SMALL_ORDER: u32 = 8;

/// The rooted (`meagre = false`) or fat-rooted special Nyström trees
/// (`meagre = true`) through order `n`, generated once each. The trees of
/// an order do not depend on the higher orders, so the small forest is a
/// prefix of the full one, indices and all.
fn forest(meagre: bool, n: u32) -> &'static Forest {
    static FORESTS: [[OnceLock<Forest>; 2]; 2] = [
        [OnceLock::new(), OnceLock::new()],
        [OnceLock::new(), OnceLock::new()],
    ];
    let full = n > SMALL_ORDER;
    let order = if full { MAX_ORDER } else { SMALL_ORDER };
    FORESTS[usize::from(meagre)][usize::from(full)].get_or_init(|| Forest::generate(order, meagre))
}

/// The stage vectors of a tableau on a forest, and their absolute
/// counterparts (from `|M|`, `|c|`), computed order by order as needed.
struct Stages<'f> {
    /// The trees through the highest order asked so far.
    forest: &'static Forest,
    meagre: bool,
    s: usize,
    /// `A` (rooted trees) or `Ā` (Nyström trees), row-major, and `|·|`.
    m: &'f [f64],
    m_abs: Vec<f64>,
    /// Stage vectors of the trees `0..u.len()/s`.
    u: Vec<f64>,
    u_abs: Vec<f64>,
    /// `M·Φ(tree)` for the kinds `0..k.len()/s` (kind 0: `c`).
    k: Vec<f64>,
    k_abs: Vec<f64>,
}

impl<'f> Stages<'f> {
    fn new(meagre: bool, m: &'f [f64], c: &[f64]) -> Self {
        let s = c.len();
        Stages {
            forest: forest(meagre, 1),
            meagre,
            s,
            m,
            m_abs: m.iter().map(|x| x.abs()).collect(),
            u: vec![1.0; s],
            u_abs: vec![1.0; s],
            k: c.to_vec(),
            k_abs: c.iter().map(|x| x.abs()).collect(),
        }
    }

    /// Moves to the full forest when order `n` is beyond the small one (its
    /// prefix: what is stored stays valid).
    fn widen(&mut self, n: u32) {
        if n >= self.forest.starts.len() as u32 {
            self.forest = forest(self.meagre, n);
        }
    }

    fn stored(&self) -> usize {
        self.u.len() / self.s
    }

    /// Stores the stage vectors of every tree of order ≤ `n`, and the kinds
    /// of child they need.
    fn store_through(&mut self, n: u32) {
        self.widen(n);
        let s = self.s;
        let end = self.forest.starts[n as usize];
        let more = end.saturating_sub(self.stored()) * s;
        self.u.reserve(more);
        self.u_abs.reserve(more);
        while self.stored() < end {
            let t = self.stored();
            let (rest, first) = self.forest.nodes[t]
                .graft
                .expect("τ is stored from the start");
            // The kind's tree is smaller than t, so stored.
            while self.k.len() / s <= first {
                self.add_kind();
            }
            for i in 0..s {
                self.u.push(self.u[rest * s + i] * self.k[first * s + i]);
                self.u_abs
                    .push(self.u_abs[rest * s + i] * self.k_abs[first * s + i]);
            }
        }
    }

    /// `M·Φ(t)` (and `|M|·Φ̄(t)`) for the next kind, made from the stored tree `t`.
    fn add_kind(&mut self) {
        let s = self.s;
        let kind = self.k.len() / s;
        let t = self.forest.kind_tree(kind).expect("kind 0 is c");
        let (u, u_abs) = (&self.u[t * s..(t + 1) * s], &self.u_abs[t * s..(t + 1) * s]);
        for i in 0..s {
            let row = &self.m[i * s..(i + 1) * s];
            let row_abs = &self.m_abs[i * s..(i + 1) * s];
            let value: f64 = row.iter().zip(u).map(|(a, x)| a * x).sum();
            let bound: f64 = row_abs.iter().zip(u_abs).map(|(a, x)| a * x).sum();
            self.k.push(value);
            self.k_abs.push(bound);
        }
    }

    /// Stores the kinds of child of order < `n`: those the trees of order
    /// `n` hang.
    fn kinds_below(&mut self, n: u32) {
        let s = self.s;
        while let Some(kind) = self.forest.kinds.get(self.k.len() / s) {
            if kind.order >= n {
                break;
            }
            self.add_kind();
        }
    }

    /// `(Σ_i w_i·Φ_i(t), Σ_i |w_i|·Φ̄_i(t))` for every tree `t` of order `n`,
    /// in the forest's order.
    fn weights(&mut self, n: u32, w: &[f64]) -> Vec<(f64, f64)> {
        let s = self.s;
        self.widen(n);
        if n == 1 {
            return vec![(w.iter().sum(), w.iter().map(|x| x.abs()).sum())];
        }
        self.store_through(n - 1);
        self.kinds_below(n);
        self.forest
            .range(n)
            .map(|t| {
                let (rest, first) = self.forest.nodes[t].graft.expect("order ≥ 2");
                let u = &self.u[rest * s..(rest + 1) * s];
                let k = &self.k[first * s..(first + 1) * s];
                let u_abs = &self.u_abs[rest * s..(rest + 1) * s];
                let k_abs = &self.k_abs[first * s..(first + 1) * s];
                let value = w.iter().zip(u).zip(k).map(|((w, u), k)| w * u * k).sum();
                let bound = w
                    .iter()
                    .zip(u_abs)
                    .zip(k_abs)
                    .map(|((w, u), k)| w.abs() * u * k)
                    .sum();
                (value, bound)
            })
            .collect()
    }

    /// `(Σ_i w_i·Φ_i(t), Σ_i |w_i|·Φ̄_i(t))` for every tree `t` of order `n`
    /// with the stage vectors themselves (not one more child): the position
    /// weights of Nyström trees.
    fn stage_weights(&mut self, n: u32, w: &[f64]) -> Vec<(f64, f64)> {
        let s = self.s;
        self.store_through(n);
        self.forest
            .range(n)
            .map(|t| {
                let (u, u_abs) = (&self.u[t * s..(t + 1) * s], &self.u_abs[t * s..(t + 1) * s]);
                let value = w.iter().zip(u).map(|(a, x)| a * x).sum();
                let bound = w.iter().zip(u_abs).map(|(a, x)| a.abs() * x).sum();
                (value, bound)
            })
            .collect()
    }
}

/// `|value − exact| ≤ n·η·bound`: see the module docs.
fn holds(value: f64, bound: f64, n: u32, exact: f64) -> bool {
    (value - exact).abs() <= f64::from(n) * COEFFICIENT_PRECISION * bound
}

/// Why coefficients do not make a tableau.
#[derive(Clone, Debug, PartialEq)]
pub struct TableauError(pub String);

impl fmt::Display for TableauError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TableauError {}

/// `c_i = Σ_j a_ij` to the relative precision `η` of the row's size:
/// `|c_i − Σ_j a_ij| ≤ η·(|c_i| + Σ_j |a_ij|)`.
pub(crate) fn row_sum_agrees(row: &[f64], c: f64) -> bool {
    let sum: f64 = row.iter().sum();
    let size: f64 = c.abs() + row.iter().map(|a| a.abs()).sum::<f64>();
    (sum - c).abs() <= COEFFICIENT_PRECISION * size
}

/// `s` rows of `s` finite numbers, flattened row-major.
fn square<R: AsRef<[f64]>>(name: &str, rows: &[R], s: usize) -> Result<Vec<f64>, TableauError> {
    if rows.len() != s {
        return Err(TableauError(format!(
            "{name} has {} rows, expected {s}",
            rows.len()
        )));
    }
    let mut flat = Vec::with_capacity(s * s);
    for (i, row) in rows.iter().enumerate() {
        let row = row.as_ref();
        if row.len() != s {
            return Err(TableauError(format!(
                "{name}: row {} has {} entries, expected {s}",
                i + 1,
                row.len()
            )));
        }
        flat.extend_from_slice(row);
    }
    Ok(flat)
}

fn vector(name: &str, v: &[f64], s: usize) -> Result<(), TableauError> {
    if v.len() != s {
        return Err(TableauError(format!(
            "{name} has {} entries, expected {s}",
            v.len()
        )));
    }
    Ok(())
}

fn finite(name: &str, v: &[f64]) -> Result<(), TableauError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(TableauError(format!(
            "{name}: entry {} is not finite",
            i + 1
        ))),
        None => Ok(()),
    }
}

/// One of the trees of [`RootedTrees`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tree {
    /// `|t|`, the number of vertices.
    pub order: u32,
    /// `γ(t)`.
    pub density: u64,
    /// `σ(t)`.
    pub symmetry: u64,
    /// Bracket notation: `τ`, `[τ]`, `[τ,τ]`, `[[τ]]`, … (children in
    /// generation order).
    pub notation: String,
}

/// Butcher's rooted trees up to [`MAX_ORDER`], in the order the error
/// coefficients of [`ButcherTableau::error_coefficients`] are listed.
#[derive(Clone, Copy, Debug)]
pub struct RootedTrees(&'static Forest);

impl Default for RootedTrees {
    fn default() -> Self {
        Self::new()
    }
}

impl RootedTrees {
    /// The trees (generated once per process).
    pub fn new() -> Self {
        RootedTrees(forest(false, MAX_ORDER))
    }

    /// The number of trees of order `n` (`1 ≤ n ≤ MAX_ORDER`; 0 otherwise).
    pub fn count(&self, n: u32) -> usize {
        if (1..=MAX_ORDER).contains(&n) {
            self.0.range(n).len()
        } else {
            0
        }
    }

    /// The trees of order `n` (`1 ≤ n ≤ MAX_ORDER`; none otherwise).
    pub fn of_order(&self, n: u32) -> impl Iterator<Item = Tree> + '_ {
        let range = if (1..=MAX_ORDER).contains(&n) {
            self.0.range(n)
        } else {
            0..0
        };
        range.map(|t| {
            let node = self.0.nodes[t];
            Tree {
                order: node.order,
                density: node.density,
                symmetry: node.symmetry,
                notation: self.notation(t),
            }
        })
    }

    fn notation(&self, t: usize) -> String {
        if t == 0 {
            return "τ".into();
        }
        let mut children = self.0.children(t);
        children.reverse();
        let inner: Vec<String> = children.into_iter().map(|k| self.notation(k)).collect();
        format!("[{}]", inner.join(","))
    }
}

/// A Butcher tableau `(A, b, c)` to check against the order conditions.
///
/// ```
/// use steplab::method::trees::ButcherTableau;
///
/// let a = [[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
/// let b = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];
/// let rk4 = ButcherTableau::new(&a, &b, &[0.0, 0.5, 0.5, 1.0]).unwrap();
/// assert_eq!(rk4.order(), 4);
/// // nodepy's A⁽⁵⁾ of RK4, √1745/2880.
/// assert!((rk4.principal_error().unwrap() - 1745f64.sqrt() / 2880.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ButcherTableau {
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
}

impl ButcherTableau {
    /// The tableau of `s` stages: `a` is `s` rows of `s`, `b` and `c` have
    /// `s` entries, all finite, and `c = A𝟙` row by row to the precision of
    /// [`COEFFICIENT_PRECISION`] relative to the row's size
    /// (`|c_i − Σ_j a_ij| ≤ η·(|c_i| + Σ_j |a_ij|)`).
    pub fn new<R: AsRef<[f64]>>(a: &[R], b: &[f64], c: &[f64]) -> Result<Self, TableauError> {
        let s = b.len();
        if s == 0 {
            return Err(TableauError("b is empty: a tableau needs a stage".into()));
        }
        let flat = square("a", a, s)?;
        vector("c", c, s)?;
        finite("a", &flat)?;
        finite("b", b)?;
        finite("c", c)?;
        for i in 0..s {
            if !row_sum_agrees(&flat[i * s..(i + 1) * s], c[i]) {
                return Err(TableauError(format!(
                    "c[{}] = {} but row {} of a sums to {}",
                    i + 1,
                    crate::input::exact(c[i]),
                    i + 1,
                    crate::input::exact(flat[i * s..(i + 1) * s].iter().sum::<f64>())
                )));
            }
        }
        Ok(ButcherTableau {
            a: flat,
            b: b.to_vec(),
            c: c.to_vec(),
        })
    }

    /// The number of stages.
    pub fn stages(&self) -> usize {
        self.b.len()
    }

    fn stages_on(&self) -> Stages<'_> {
        Stages::new(false, &self.a, &self.c)
    }

    /// The order `p ≤ MAX_ORDER`: the largest `p` with `Φ(t) = 1/γ(t)` for
    /// every tree of order ≤ `p` (0 when `Σ b_i ≠ 1`; [`MAX_ORDER`] means at
    /// least that).
    pub fn order(&self) -> u32 {
        self.order_of_weights(&self.b)
    }

    /// The order of the solution with weights `w` in place of `b` (an
    /// embedded `b̂`), with this tableau's `A` and `c`.
    ///
    /// # Panics
    /// When `w` does not have one weight per stage.
    pub fn order_of_weights(&self, w: &[f64]) -> u32 {
        assert_eq!(w.len(), self.stages(), "one weight per stage");
        let mut stages = self.stages_on();
        for n in 1..=MAX_ORDER {
            let weights = stages.weights(n, w);
            let forest = stages.forest;
            let all = forest.range(n).zip(weights).all(|(t, (value, bound))| {
                holds(value, bound, n, 1.0 / forest.nodes[t].density as f64)
            });
            if !all {
                return n - 1;
            }
        }
        MAX_ORDER
    }

    /// The order of the error estimate `Σ_i (b_i − b̂_i)·k_i` of an embedded
    /// pair: the largest `q` with `Φ_b(t) = Φ_b̂(t)` for every tree of order
    /// ≤ `q` (the estimate is `O(h^{q+1})`), each pair compared to
    /// `|t|·η·(Φ̄_b(t) + Φ̄_b̂(t))`. `None` when they agree through
    /// [`MAX_ORDER`]: the estimate vanishes identically (as when `b̂ = b`).
    ///
    /// # Panics
    /// When `b_hat` does not have one weight per stage.
    pub fn estimate_order(&self, b_hat: &[f64]) -> Option<u32> {
        assert_eq!(b_hat.len(), self.stages(), "one weight per stage");
        let mut stages = self.stages_on();
        for n in 1..=MAX_ORDER {
            let main = stages.weights(n, &self.b);
            let embedded = stages.weights(n, b_hat);
            let agree = main
                .iter()
                .zip(&embedded)
                .all(|((p, pb), (q, qb))| holds(*p - *q, pb + qb, n, 0.0));
            if !agree {
                return Some(n - 1);
            }
        }
        None
    }

    /// The error coefficients `τ(t) = (Φ(t) − 1/γ(t))/σ(t)` of the trees of
    /// order `q`, in the order of [`RootedTrees::of_order`] (empty outside
    /// `1..=MAX_ORDER`).
    pub fn error_coefficients(&self, q: u32) -> Vec<f64> {
        if !(1..=MAX_ORDER).contains(&q) {
            return Vec::new();
        }
        let mut stages = self.stages_on();
        let weights = stages.weights(q, &self.b);
        let forest = stages.forest;
        forest
            .range(q)
            .zip(weights)
            .map(|(t, (value, _))| {
                let node = forest.nodes[t];
                (value - 1.0 / node.density as f64) / node.symmetry as f64
            })
            .collect()
    }

    /// `A^{(q)} = ‖τ^{(q)}‖₂`, the 2-norm of the error coefficients of order
    /// `q` (nodepy's `error_metrics`).
    pub fn error_norm(&self, q: u32) -> f64 {
        self.error_coefficients(q)
            .iter()
            .map(|t| t * t)
            .sum::<f64>()
            .sqrt()
    }

    /// The principal error coefficient `A^{(p+1)}`, `p` the order; `None`
    /// when `p = MAX_ORDER` (no higher trees are generated) or `p = 0`.
    pub fn principal_error(&self) -> Option<f64> {
        match self.order() {
            0 | MAX_ORDER => None,
            p => Some(self.error_norm(p + 1)),
        }
    }
}

/// The orders of a Runge–Kutta–Nyström method's two solutions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NystromOrders {
    /// Order of `x₊` (local error `O(h^{p+1})`).
    pub position: u32,
    /// Order of `v₊`.
    pub velocity: u32,
}

impl NystromOrders {
    /// The order of the method: the lower of the two.
    pub fn method(&self) -> u32 {
        self.position.min(self.velocity)
    }
}

/// A Runge–Kutta–Nyström method for `x'' = f(x)`: nodes `c`, coupling `Ā`,
/// position weights `b̄`, velocity weights `b` (see the module docs).
///
/// ```
/// use steplab::method::trees::NystromTableau;
///
/// // Nyström's classical three-stage method of order 4.
/// let a = [[0.0, 0.0, 0.0], [0.125, 0.0, 0.0], [0.0, 0.5, 0.0]];
/// let m = NystromTableau::new(&[0.0, 0.5, 1.0], &a, &[1.0 / 6.0, 1.0 / 3.0, 0.0],
///     &[1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0]).unwrap();
/// assert_eq!(m.orders().method(), 4);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct NystromTableau {
    c: Vec<f64>,
    a: Vec<f64>,
    b_bar: Vec<f64>,
    b: Vec<f64>,
}

impl NystromTableau {
    /// The method of `s = b.len()` stages: `a` is `s` rows of `s`, `c` and
    /// `b_bar` have `s` entries, all finite. (`Ā𝟙 = c²/2` is not required:
    /// the conditions include it where the order needs it.)
    pub fn new<R: AsRef<[f64]>>(
        c: &[f64],
        a: &[R],
        b_bar: &[f64],
        b: &[f64],
    ) -> Result<Self, TableauError> {
        let s = b.len();
        if s == 0 {
            return Err(TableauError("b is empty: a method needs a stage".into()));
        }
        let flat = square("ā", a, s)?;
        vector("c", c, s)?;
        vector("b̄", b_bar, s)?;
        for (name, v) in [("c", c), ("ā", &flat[..]), ("b̄", b_bar), ("b", b)] {
            finite(name, v)?;
        }
        Ok(NystromTableau {
            c: c.to_vec(),
            a: flat,
            b_bar: b_bar.to_vec(),
            b: b.to_vec(),
        })
    }

    /// The orders of the position and the velocity, each at most [`MAX_ORDER`]
    /// (which means at least that).
    pub fn orders(&self) -> NystromOrders {
        let mut stages = Stages::new(true, &self.a, &self.c);
        let exact = |forest: &Forest, t: usize| 1.0 / forest.nodes[t].density as f64;
        let mut velocity = None;
        let mut position = None;
        for n in 1..=MAX_ORDER {
            if velocity.is_none() {
                let weights = stages.weights(n, &self.b);
                let forest = stages.forest;
                let ok = forest
                    .range(n)
                    .zip(weights)
                    .all(|(t, (v, bound))| holds(v, bound, n, exact(forest, t)));
                if !ok {
                    velocity = Some(n - 1);
                }
            }
            // Order 1 of the position is built in; order n ≥ 2 hangs the fat
            // trees of order n − 1 below a meagre root.
            if position.is_none() && n >= 2 {
                let weights = stages.stage_weights(n - 1, &self.b_bar);
                let forest = stages.forest;
                let ok = forest
                    .range(n - 1)
                    .zip(weights)
                    .all(|(t, (v, bound))| holds(v, bound, n, exact(forest, t) / f64::from(n)));
                if !ok {
                    position = Some(n - 1);
                }
            }
            if velocity.is_some() && position.is_some() {
                break;
            }
        }
        NystromOrders {
            position: position.unwrap_or(MAX_ORDER),
            velocity: velocity.unwrap_or(MAX_ORDER),
        }
    }
}

/// The number of order conditions of exactly order `n` (`1 ≤ n ≤ MAX_ORDER`)
/// on the position and on the velocity of a Runge–Kutta–Nyström method for
/// `x'' = f(x)`, `(position, velocity)`: the special Nyström trees of order
/// `n` with a meagre and with a fat root. The position's one condition of
/// order 1 is built into the method and counted.
pub fn nystrom_conditions(n: u32) -> (usize, usize) {
    let forest = forest(true, MAX_ORDER);
    let fat = |n: u32| {
        if (1..=MAX_ORDER).contains(&n) {
            forest.range(n).len()
        } else {
            0
        }
    };
    let position = if n == 1 { 1 } else { fat(n - 1) };
    (position, fat(n))
}

/// The splitting `for k: x ← x + a_k·h·v; v ← v + b_k·h·f(x)` as the
/// Runge–Kutta–Nyström method it is on `x'' = f(x)` (see the module docs).
pub fn splitting_as_nystrom(drift: &[f64], kick: &[f64]) -> Result<NystromTableau, TableauError> {
    vector("kick", kick, drift.len())?;
    let s = drift.len();
    let cumulative: Vec<f64> = drift
        .iter()
        .scan(0.0, |sum, a| {
            *sum += a;
            Some(*sum)
        })
        .collect();
    let total = cumulative.last().copied().unwrap_or(0.0);
    let a: Vec<Vec<f64>> = (0..s)
        .map(|k| {
            (0..s)
                .map(|j| {
                    if j < k {
                        kick[j] * (cumulative[k] - cumulative[j])
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let b_bar: Vec<f64> = (0..s).map(|k| kick[k] * (total - cumulative[k])).collect();
    NystromTableau::new(&cumulative, &a, &b_bar, kick)
}

/// The order of a splitting on `x'' = f(x)`: the lower of its position and
/// velocity orders as a Runge–Kutta–Nyström method, at most [`MAX_ORDER`].
/// 0 when the drifts or kicks do not sum to 1.
pub fn splitting_order(drift: &[f64], kick: &[f64]) -> Result<u32, TableauError> {
    let consistent = |v: &[f64]| holds(v.iter().sum(), v.iter().map(|x| x.abs()).sum(), 1, 1.0);
    let method = splitting_as_nystrom(drift, kick)?;
    if !consistent(drift) {
        return Ok(0);
    }
    Ok(method.orders().method())
}
