//! The catalogue: every built-in method and parameterised family, once, as
//! nodepy's `loadRKM` holds its tableaux. The spec parser, `steplab methods`,
//! the CLI's family flags and `steplab family` all read it; adding a method
//! whose step code exists is one entry here.
//!
//! ```
//! use steplab::method::{CATALOGUE, Method};
//!
//! let hht = CATALOGUE.iter().find(|e| e.name == "hht-alpha").unwrap();
//! assert_eq!(hht.parameters[0].key, "alpha");
//! let m: Method = "hht-alpha:alpha=-1/3".parse().unwrap();
//! assert_eq!(m.name(), "hht-alpha:alpha=-0.3333333333333333");
//! ```

use std::sync::Arc;

use super::{
    Alpha, Cowell, Method, Newmark, Nystrom, SpecError, Splitting, Tableau, WilsonTheta, read_lmm2,
    read_nystrom, read_splitting, read_tableau,
};

/// A family parameter: its key, range, default member and default sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameter {
    /// The key in a spec (`rho` in `generalized-alpha:rho=0.8`) and the CLI flag (`--rho`).
    pub key: &'static str,
    /// Lowest value.
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_included: bool,
    /// Highest value (included).
    pub max: f64,
    /// The member a bare family name means, and the one `methods` lists.
    pub default: f64,
    /// How figures write it (`β`, `ρ∞`).
    pub symbol: &'static str,
    /// The range `steplab family` sweeps when none is given.
    pub sweep: (f64, f64),
    /// The range of its axis in a family's parameter plane (`plot family --plane`).
    pub plane: (f64, f64),
    /// What the range means, for messages and `--help`.
    pub meaning: &'static str,
}

impl Parameter {
    /// True when `v` is in the range.
    pub fn admits(&self, v: f64) -> bool {
        let above = if self.min_included {
            v >= self.min
        } else {
            v > self.min
        };
        above && v <= self.max
    }
}

/// One built-in method, or a family of them.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    /// The spec name.
    pub name: &'static str,
    /// The family it belongs to (the module that defines its step).
    pub family: &'static str,
    /// Its parameters (none for a single method).
    pub parameters: &'static [Parameter],
    /// The method with these parameter values (in `parameters` order, each admitted).
    pub build: fn(&[f64]) -> Method,
    /// One of the lecture notes' methods (what the report draws by default).
    pub seed: bool,
    /// Listed by `steplab methods` (a family by its default member).
    pub listed: bool,
    /// Where it is published.
    pub reference: &'static str,
}

const ALPHA: Parameter = Parameter {
    key: "alpha",
    symbol: "α",
    min: -1.0 / 3.0,
    min_included: true,
    max: 0.0,
    default: -0.1,
    sweep: (-1.0 / 3.0, 0.0),
    plane: (-1.0 / 3.0, 0.0),
    meaning: "α ∈ [−1/3, 0]: second order and unconditionally stable only there",
};

const fn single(
    name: &'static str,
    family: &'static str,
    build: fn(&[f64]) -> Method,
    seed: bool,
    reference: &'static str,
) -> Entry {
    Entry {
        name,
        family,
        parameters: &[],
        build,
        seed,
        listed: true,
        reference,
    }
}

fn newmark(beta: f64, gamma: f64) -> Method {
    Method::Newmark(Newmark { beta, gamma })
}

/// Every built-in method and family, in the order `steplab methods` lists
/// them: the notes' methods, the structural-dynamics families, the Gauss
/// methods, BDF2, the symplectic splittings and the embedded pairs.
pub const CATALOGUE: &[Entry] = &[
    single(
        "forward-euler",
        "runge-kutta",
        |_| Method::ForwardEuler,
        true,
        "Euler 1768; Hairer, Nørsett, Wanner, Solving ODEs I, §I.7",
    ),
    single(
        "backward-euler",
        "implicit-rule",
        |_| Method::BackwardEuler,
        true,
        "Hairer and Wanner, Solving ODEs II, §IV.3",
    ),
    single(
        "trapezoidal",
        "implicit-rule",
        |_| Method::Trapezoidal,
        true,
        "Hairer and Wanner, Solving ODEs II, §IV.3",
    ),
    single(
        "rk3",
        "runge-kutta",
        |_| Method::Rk3,
        true,
        "Kutta 1901, Z. Math. Phys. 46",
    ),
    single(
        "rk4",
        "runge-kutta",
        |_| Method::Rk4,
        true,
        "Kutta 1901, Z. Math. Phys. 46",
    ),
    single(
        "symplectic-euler",
        "symplectic",
        |_| Method::SymplecticEuler,
        true,
        "Hairer, Lubich, Wanner, Geometric Numerical Integration, §I.1.2",
    ),
    single(
        "leapfrog",
        "symplectic",
        |_| Method::Leapfrog,
        true,
        "Hairer, Lubich, Wanner, Geometric Numerical Integration, §I.1.4",
    ),
    single(
        "newmark-average-acceleration",
        "newmark",
        |_| newmark(0.25, 0.5),
        true,
        "Newmark 1959, J. Eng. Mech. Div. ASCE 85",
    ),
    single(
        "central-difference",
        "newmark",
        |_| newmark(0.0, 0.5),
        true,
        "Newmark 1959, J. Eng. Mech. Div. ASCE 85",
    ),
    single(
        "linear-acceleration",
        "newmark",
        |_| newmark(1.0 / 6.0, 0.5),
        true,
        "Newmark 1959, J. Eng. Mech. Div. ASCE 85",
    ),
    single(
        "fox-goodwin",
        "newmark",
        |_| newmark(1.0 / 12.0, 0.5),
        true,
        "Fox and Goodwin 1949, Proc. Camb. Phil. Soc. 45",
    ),
    Entry {
        name: "newmark",
        family: "newmark",
        parameters: &[
            Parameter {
                key: "beta",
                symbol: "β",
                min: 0.0,
                min_included: true,
                max: 10.0,
                default: 0.25,
                sweep: (0.0, 0.5),
                plane: (0.0, 0.5),
                meaning: "β ∈ [0, 10] (β = 1/4 with γ = 1/2 is average acceleration; larger β gives no member anyone uses)",
            },
            Parameter {
                key: "gamma",
                symbol: "γ",
                min: 0.0,
                min_included: false,
                max: 10.0,
                default: 0.5,
                sweep: (0.5, 0.5),
                plane: (0.4, 1.0),
                meaning: "γ ∈ (0, 10] (γ = 1/2 damps nothing; every γ < 1/2 is unstable)",
            },
        ],
        build: |v| newmark(v[0], v[1]),
        seed: false,
        listed: false,
        reference: "Newmark 1959, J. Eng. Mech. Div. ASCE 85",
    },
    Entry {
        name: "generalized-alpha",
        family: "alpha",
        parameters: &[Parameter {
            key: "rho",
            symbol: "ρ∞",
            min: 0.0,
            min_included: true,
            max: 1.0,
            default: 0.8,
            sweep: (0.0, 1.0),
            plane: (0.0, 1.0),
            meaning: "ρ∞ ∈ [0, 1]: 0 annihilates the highest frequencies in one step, 1 keeps them",
        }],
        build: |v| Method::Alpha(Alpha::generalized(v[0])),
        seed: false,
        listed: true,
        reference: "Chung and Hulbert 1993, J. Appl. Mech. 60",
    },
    Entry {
        name: "hht-alpha",
        family: "alpha",
        parameters: &[ALPHA],
        build: |v| Method::Alpha(Alpha::hht(v[0])),
        seed: false,
        listed: true,
        reference: "Hilber, Hughes and Taylor 1977, Earthquake Eng. Struct. Dyn. 5",
    },
    Entry {
        name: "wbz-alpha",
        family: "alpha",
        parameters: &[ALPHA],
        build: |v| Method::Alpha(Alpha::wbz(v[0])),
        seed: false,
        listed: true,
        reference: "Wood, Bossak and Zienkiewicz 1980, Int. J. Numer. Meth. Eng. 15",
    },
    Entry {
        name: "wilson-theta",
        family: "wilson-theta",
        parameters: &[Parameter {
            key: "theta",
            symbol: "θ",
            min: 1.0,
            min_included: true,
            max: 100.0,
            default: 1.4,
            sweep: (1.0, 2.0),
            plane: (1.0, 2.0),
            meaning: "θ ∈ [1, 100] (θ = 1 is linear acceleration; unconditionally stable from θ = (1 + √3)/2 ≈ 1.366)",
        }],
        build: |v| Method::WilsonTheta(WilsonTheta { theta: v[0] }),
        seed: false,
        listed: true,
        reference: "Wilson, Farhoomand and Bathe 1973, Earthquake Eng. Struct. Dyn. 1",
    },
    single(
        "bathe",
        "composite",
        |_| Method::Bathe,
        false,
        "Bathe and Baig 2005, Computers & Structures 83",
    ),
    single(
        "implicit-midpoint",
        "runge-kutta",
        |_| Method::Tableau(Arc::new(Tableau::implicit_midpoint())),
        false,
        "Hairer, Nørsett, Wanner, Solving ODEs I, §II.7",
    ),
    single(
        "gauss-legendre-2",
        "runge-kutta",
        |_| Method::Tableau(Arc::new(Tableau::gauss_legendre_2())),
        false,
        "Butcher 1964, Math. Comp. 18; Hairer, Nørsett, Wanner, Solving ODEs I, §II.7",
    ),
    single(
        "bdf2",
        "multistep",
        |_| Method::Bdf2,
        false,
        "Curtiss and Hirschfelder 1952, PNAS 38; Hairer and Wanner, Solving ODEs II, §V.1",
    ),
    single(
        "numerov",
        "multistep",
        |_| Method::Cowell(Arc::new(Cowell::numerov())),
        false,
        "Numerov 1924, Astron. Nachr. 230; Hairer, Nørsett and Wanner, Solving ODEs I, §III.10",
    ),
    single(
        "stormer-cowell4",
        "multistep",
        |_| Method::Cowell(Arc::new(Cowell::stormer_cowell4())),
        false,
        "Störmer 1907; Hairer, Nørsett and Wanner, Solving ODEs I, §III.10 (Table 10.1)",
    ),
    single(
        "velocity-verlet",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::velocity_verlet())),
        false,
        "Swope, Andersen, Berens and Wilson 1982, J. Chem. Phys. 76",
    ),
    single(
        "position-verlet",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::position_verlet())),
        false,
        "Tuckerman, Berne and Martyna 1992, J. Chem. Phys. 97",
    ),
    single(
        "symplectic-euler-b",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::symplectic_euler_b())),
        false,
        "Hairer, Lubich, Wanner, Geometric Numerical Integration, §VI.3",
    ),
    single(
        "stormer-verlet",
        "multistep",
        |_| Method::Stormer,
        false,
        "Störmer 1907; Verlet 1967, Phys. Rev. 159",
    ),
    single(
        "forest-ruth",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::forest_ruth())),
        false,
        "Forest and Ruth 1990, Physica D 43",
    ),
    single(
        "yoshida4",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::yoshida4())),
        false,
        "Yoshida 1990, Phys. Lett. A 150",
    ),
    single(
        "yoshida6",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::yoshida6())),
        false,
        "Yoshida 1990, Phys. Lett. A 150, Table 1 (solution A)",
    ),
    single(
        "pefrl",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::pefrl())),
        false,
        "Omelyan, Mryglod and Folk 2002, Comput. Phys. Commun. 146",
    ),
    single(
        "blanes-moan-srkn6b",
        "splitting",
        |_| Method::Splitting(Arc::new(Splitting::blanes_moan_srkn6b())),
        false,
        "Blanes and Moan 2002, J. Comput. Appl. Math. 142, Table 3",
    ),
    single(
        "nystrom4",
        "nystrom",
        |_| Method::Nystrom(Arc::new(Nystrom::classical4())),
        false,
        "Nyström 1925, Acta Soc. Sci. Fenn. 50; Hairer, Nørsett and Wanner, Solving ODEs I, §II.14",
    ),
    single(
        "dopri5",
        "runge-kutta",
        |_| Method::Dopri5,
        false,
        "Dormand and Prince 1980, J. Comput. Appl. Math. 6",
    ),
    single(
        "dop853",
        "runge-kutta",
        |_| Method::Tableau(Arc::new(Tableau::dop853())),
        false,
        "Prince and Dormand 1981, J. Comput. Appl. Math. 7; Hairer, Nørsett and Wanner, Solving ODEs I, §II.10",
    ),
    single(
        "bs3",
        "runge-kutta",
        |_| Method::Bs3,
        false,
        "Bogacki and Shampine 1989, Appl. Math. Lett. 2",
    ),
    single(
        "heun",
        "runge-kutta",
        |_| Method::Tableau(Arc::new(Tableau::heun())),
        false,
        "Heun 1900, Z. Math. Phys. 45; Hairer, Nørsett, Wanner, Solving ODEs I, §II.1",
    ),
];

/// A method read from a file: its spec prefix, what it holds and its reader.
pub struct FileKind {
    /// The prefix before the path (`rk` in `rk:FILE.toml`).
    pub prefix: &'static str,
    /// What the file holds.
    pub holds: &'static str,
    /// Reads the method from the path.
    pub read: fn(&str) -> Result<Method, SpecError>,
}

/// The kinds of method file.
pub const FILE_KINDS: &[FileKind] = &[
    FileKind {
        prefix: "rk",
        holds: "a Butcher tableau (a, b, c; optional b_embedded)",
        read: |path| read_tableau(path).map(|t| Method::Tableau(Arc::new(t))),
    },
    FileKind {
        prefix: "partitioned",
        holds: "a splitting (drift and kick coefficients)",
        read: |path| read_splitting(path).map(|s| Method::Splitting(Arc::new(s))),
    },
    FileKind {
        prefix: "rkn",
        holds: "an explicit Runge–Kutta–Nyström method (c, a_bar, b_bar, b; optional a for stage velocities)",
        read: |path| read_nystrom(path).map(|n| Method::Nystrom(Arc::new(n))),
    },
    FileKind {
        prefix: "lmm2",
        holds: "a second-order linear multistep method (alpha, beta for Σ α_j x_{n+j} = Δt² Σ β_j a_{n+j}; optional start)",
        read: |path| read_lmm2(path).map(|m| Method::Cowell(Arc::new(m))),
    },
];

/// The entry called `name`.
pub fn entry(name: &str) -> Option<&'static Entry> {
    CATALOGUE.iter().find(|e| e.name == name)
}

/// The parameterised families, in catalogue order.
pub fn families() -> impl Iterator<Item = &'static Entry> {
    CATALOGUE.iter().filter(|e| !e.parameters.is_empty())
}

/// A parameter value as a spec writes it: the shortest decimal that reads
/// back exactly, in scientific notation for very small and very large
/// magnitudes (`1e-300`, not 300 digits).
pub fn value_text(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The spec name of a family member: `hht-alpha:alpha=-0.1`,
/// `newmark:beta=0.3,gamma=0.6`.
pub fn member_name(family: &str, values: &[f64]) -> String {
    let keys = entry(family).map_or(&[][..], |e| e.parameters);
    let pairs: Vec<String> = keys
        .iter()
        .zip(values)
        .map(|(p, v)| format!("{}={}", p.key, value_text(*v)))
        .collect();
    format!("{family}:{}", pairs.join(","))
}

/// Every spec form, for messages: names, family forms, file forms.
pub fn known_names() -> String {
    let mut names: Vec<String> = CATALOGUE
        .iter()
        .map(|e| {
            if e.parameters.is_empty() {
                e.name.to_string()
            } else {
                let keys: Vec<String> = e
                    .parameters
                    .iter()
                    .map(|p| format!("{}=X", p.key))
                    .collect();
                format!("{}:{}", e.name, keys.join(","))
            }
        })
        .collect();
    names.extend(FILE_KINDS.iter().map(|k| format!("{}:FILE.toml", k.prefix)));
    names.join(", ")
}

/// Parses a number: a decimal or a fraction `p/q` (either may be negative).
pub fn parse_value(key: &str, text: &str) -> Result<f64, SpecError> {
    let bad = || {
        SpecError(format!(
            "{key} has value '{text}', which is not a number (write e.g. 0.25 or 1/4)"
        ))
    };
    let value = match text.split_once('/') {
        Some((p, q)) => {
            let p: f64 = p.trim().parse().map_err(|_| bad())?;
            let q: f64 = q.trim().parse().map_err(|_| bad())?;
            p / q
        }
        None => text.trim().parse().map_err(|_| bad())?,
    };
    if !value.is_finite() {
        return Err(SpecError(format!(
            "{key} must be a finite number, got '{text}'"
        )));
    }
    Ok(value)
}

/// The method a spec names: `name`, `family:key=value,…` (every key of the
/// family at most once; a key left out takes its default), or `prefix:FILE`.
///
/// ```
/// use steplab::method::catalogue::parse;
/// use steplab::method::{Method, Newmark};
///
/// // A family member by its parameters, fractions allowed; γ keeps its default 1/2.
/// let m = parse("newmark:beta=1/6").unwrap();
/// assert_eq!(m, Method::Newmark(Newmark { beta: 1.0 / 6.0, gamma: 0.5 }));
/// // A named member is the same method as its parameters.
/// assert_eq!(parse("linear-acceleration").unwrap(), m);
/// // Out of range or unknown: refused, saying why.
/// assert!(parse("newmark:gamma=0").unwrap_err().0.contains("out of range"));
/// assert!(parse("rk5").unwrap_err().0.contains("known methods are"));
/// ```
pub fn parse(spec: &str) -> Result<Method, SpecError> {
    let spec = spec.trim();
    let (name, params) = match spec.split_once(':') {
        Some((name, params)) => (name.trim(), Some(params)),
        None => (spec, None),
    };
    if let Some(kind) = FILE_KINDS.iter().find(|k| k.prefix == name) {
        return match params.map(str::trim).filter(|p| !p.is_empty()) {
            Some(path) => (kind.read)(path),
            None => Err(SpecError(format!(
                "method '{name}' needs a file: {name}:FILE.toml holding {} (see examples/methods/)",
                kind.holds
            ))),
        };
    }
    let entry = entry(name).ok_or_else(|| {
        SpecError(format!(
            "unknown method '{name}': known methods are {}",
            known_names()
        ))
    })?;
    if entry.parameters.is_empty() {
        if params.is_some() {
            return Err(SpecError(format!(
                "method '{name}' takes no parameters (see `steplab methods` for those that do)"
            )));
        }
        return Ok((entry.build)(&[]));
    }
    let mut values: Vec<Option<f64>> = vec![None; entry.parameters.len()];
    for pair in params.into_iter().flat_map(|p| p.split(',')) {
        let (key, text) = pair.split_once('=').ok_or_else(|| {
            SpecError(format!(
                "malformed parameter '{}' in '{spec}': write key=value, e.g. {name}:{}={}",
                pair.trim(),
                entry.parameters[0].key,
                value_text(entry.parameters[0].default)
            ))
        })?;
        let key = key.trim();
        let slot = entry
            .parameters
            .iter()
            .position(|p| p.key == key)
            .ok_or_else(|| {
                let keys: Vec<&str> = entry.parameters.iter().map(|p| p.key).collect();
                SpecError(format!(
                    "unknown parameter '{key}' for {name}: its parameters are {}",
                    keys.join(", ")
                ))
            })?;
        if values[slot].is_some() {
            return Err(SpecError(format!(
                "parameter '{key}' given twice in '{spec}'"
            )));
        }
        let p = &entry.parameters[slot];
        let v = parse_value(&format!("parameter '{key}'"), text)?;
        if !p.admits(v) {
            return Err(SpecError(format!(
                "parameter '{key}' = {} is out of range in '{spec}': {}",
                value_text(v),
                p.meaning
            )));
        }
        values[slot] = Some(v);
    }
    let values: Vec<f64> = values
        .iter()
        .zip(entry.parameters)
        .map(|(v, p)| v.unwrap_or(p.default))
        .collect();
    Ok((entry.build)(&values))
}

/// The default member of an entry (its parameters at their defaults).
pub fn default_member(entry: &Entry) -> Method {
    let values: Vec<f64> = entry.parameters.iter().map(|p| p.default).collect();
    (entry.build)(&values)
}

/// The single entry of `family` that builds `method` (a named Newmark
/// member: `newmark-average-acceleration`), if there is one.
pub fn named_member(family: &str, method: &Method) -> Option<&'static Entry> {
    CATALOGUE
        .iter()
        .filter(|e| e.family == family && e.parameters.is_empty())
        .find(|e| (e.build)(&[]) == *method)
}
