//! DOP853: Dormand and Prince's eighth-order explicit pair with Hairer's
//! stretched 5- and 3-order error estimate, as in Hairer's `dop853.f` and
//! scipy's `solve_ivp(method="DOP853")` (Hairer, Nørsett and Wanner,
//! Solving ODEs I, §II.10; Prince and Dormand 1981, J. Comput. Appl. Math. 7).
//!
//! Twelve stages give the eighth-order solution; a thirteenth at the new
//! point with the row `b` is the next step's first (first-same-as-last), so
//! a step costs twelve evaluations. The coefficients are the 30-digit decimals
//! of `dop853.f`, read to the nearest `f64`; the suite checks them with its
//! own order conditions (orders 8, 5 and 3).

#![allow(
    clippy::excessive_precision,
    reason = "the 30-digit decimals of dop853.f as published, read to the nearest f64"
)]

use super::Tableau;

/// Nonzero entries `(j, a_ij)` of each row `i` of `a` below the last.
const A: [&[(usize, f64)]; 12] = [
    &[],
    &[(0, 5.26001519587677318785587544488e-2)],
    &[
        (0, 1.97250569845378994544595329183e-2),
        (1, 5.91751709536136983633785987549e-2),
    ],
    &[
        (0, 2.95875854768068491816892993775e-2),
        (2, 8.87627564304205475450678981324e-2),
    ],
    &[
        (0, 2.41365134159266685502369798665e-1),
        (2, -8.84549479328286085344864962717e-1),
        (3, 9.24834003261792003115737966543e-1),
    ],
    &[
        (0, 3.7037037037037037037037037037e-2),
        (3, 1.70828608729473871279604482173e-1),
        (4, 1.25467687566822425016691814123e-1),
    ],
    &[
        (0, 3.7109375e-2),
        (3, 1.70252211019544039314978060272e-1),
        (4, 6.02165389804559606850219397283e-2),
        (5, -1.7578125e-2),
    ],
    &[
        (0, 3.70920001185047927108779319836e-2),
        (3, 1.70383925712239993810214054705e-1),
        (4, 1.07262030446373284651809199168e-1),
        (5, -1.53194377486244017527936158236e-2),
        (6, 8.27378916381402288758473766002e-3),
    ],
    &[
        (0, 6.24110958716075717114429577812e-1),
        (3, -3.36089262944694129406857109825),
        (4, -8.68219346841726006818189891453e-1),
        (5, 2.75920996994467083049415600797e1),
        (6, 2.01540675504778934086186788979e1),
        (7, -4.34898841810699588477366255144e1),
    ],
    &[
        (0, 4.77662536438264365890433908527e-1),
        (3, -2.48811461997166764192642586468),
        (4, -5.90290826836842996371446475743e-1),
        (5, 2.12300514481811942347288949897e1),
        (6, 1.52792336328824235832596922938e1),
        (7, -3.32882109689848629194453265587e1),
        (8, -2.03312017085086261358222928593e-2),
    ],
    &[
        (0, -9.3714243008598732571704021658e-1),
        (3, 5.18637242884406370830023853209),
        (4, 1.09143734899672957818500254654),
        (5, -8.14978701074692612513997267357),
        (6, -1.85200656599969598641566180701e1),
        (7, 2.27394870993505042818970056734e1),
        (8, 2.49360555267965238987089396762),
        (9, -3.0467644718982195003823669022),
    ],
    &[
        (0, 2.27331014751653820792359768449),
        (3, -1.05344954667372501984066689879e1),
        (4, -2.00087205822486249909675718444),
        (5, -1.79589318631187989172765950534e1),
        (6, 2.79488845294199600508499808837e1),
        (7, -2.85899827713502369474065508674),
        (8, -8.87285693353062954433549289258),
        (9, 1.23605671757943030647266201528e1),
        (10, 6.43392746015763530355970484046e-1),
    ],
];

/// The eighth-order weights (also the last stage's row of `a`).
const B: &[(usize, f64)] = &[
    (0, 5.42937341165687622380535766363e-2),
    (5, 4.45031289275240888144113950566),
    (6, 1.89151789931450038304281599044),
    (7, -5.8012039600105847814672114227),
    (8, 3.1116436695781989440891606237e-1),
    (9, -1.52160949662516078556178806805e-1),
    (10, 2.01365400804030348374776537501e-1),
    (11, 4.47106157277725905176885569043e-2),
];

/// `b − b̂₅`: the fifth-order estimate's coefficients (`er1 … er12` of `dop853.f`).
const E5: &[(usize, f64)] = &[
    (0, 0.1312004499419488073250102996e-1),
    (5, -0.1225156446376204440720569753e1),
    (6, -0.4957589496572501915214079952),
    (7, 0.1664377182454986536961530415e1),
    (8, -0.3503288487499736816886487290),
    (9, 0.3341791187130174790297318841),
    (10, 0.8192320648511571246570742613e-1),
    (11, -0.2235530786388629525884427845e-1),
];

/// `b̂₃`: the third-order solution's weights (`bhh1 … bhh3` of `dop853.f`).
const B3: &[(usize, f64)] = &[
    (0, 0.244094488188976377952755905512),
    (8, 0.733846688281611857341361741547),
    (11, 0.220588235294117647058823529412e-1),
];

/// The nodes: the twelve stages' and the new point's.
const C: [f64; 13] = [
    0.0,
    0.526001519587677318785587544488e-1,
    0.789002279381515978178381316732e-1,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
];

/// The 13 entries of a sparse row.
fn dense(row: &[(usize, f64)]) -> Vec<f64> {
    let mut v = vec![0.0; C.len()];
    for &(j, x) in row {
        v[j] = x;
    }
    v
}

impl Tableau {
    /// DOP853 (see the module docs): order 8, thirteen stages of which the
    /// last is the next step's first, embedded solutions of orders 5 and 3
    /// for Hairer's stretched estimate.
    ///
    /// ```
    /// use steplab::method::Tableau;
    /// use steplab::method::trees::ButcherTableau;
    ///
    /// let d = Tableau::dop853();
    /// let conditions = ButcherTableau::new(&d.a, &d.b, &d.c).unwrap();
    /// assert_eq!(conditions.order(), 8);
    /// assert_eq!(conditions.order_of_weights(d.b_embedded.as_ref().unwrap()), 5);
    /// assert_eq!(conditions.order_of_weights(d.b_stretch.as_ref().unwrap()), 3);
    /// ```
    pub fn dop853() -> Self {
        let b = dense(B);
        let mut a: Vec<Vec<f64>> = A.iter().map(|row| dense(row)).collect();
        a.push(b.clone());
        let e5 = dense(E5);
        Tableau {
            name: "dop853".into(),
            description: "Dormand–Prince 8(5,3), Hairer's DOP853 as scipy runs it: twelve evaluations per step, a stretched error estimate for adaptive steps".into(),
            order: Some(8),
            a,
            b_embedded: Some(b.iter().zip(&e5).map(|(b, e)| b - e).collect()),
            b_stretch: Some(dense(B3)),
            b,
            c: C.to_vec(),
        }
    }
}
