//! Nyström's classical fourth-order method against its closed forms: `G` on
//! `a = −ω²x` from the special three-stage form worked by hand, the
//! stability interval where `1 + tr G + det G = 0`, the phase lag and the
//! dissipation from that `G`, and the order in the general form.

use steplab::analysis::{
    Class, LimitOptions, amplification_matrix, cost_per_step, dispersion, limits, spectrum,
};
use steplab::check::{CheckOptions, Expect, check};
use steplab::method::Method;
use steplab::scene::{BuiltinScene, Oscillator};

use crate::common::root;

fn nystrom4() -> Method {
    "nystrom4".parse().unwrap()
}

/// With `w = H²`, the special form (`k₁ = −wx`, `X₂ = x + v/2 − wx/8`,
/// `X₄ = x + v + k₂/2`, `x₊ = x + v + (k₁ + 2k₂)/6`, `v₊ = v + (k₁ + 4k₂ + k₄)/6`)
/// gives `G = [[1 − w/2 + w²/24, 1 − w/6], [−w + w²/6 − w³/96, 1 − w/2 + w²/24]]`.
fn g_by_hand(h: f64) -> [[f64; 2]; 2] {
    let w = h * h;
    let diagonal = 1.0 - w / 2.0 + w * w / 24.0;
    [
        [diagonal, 1.0 - w / 6.0],
        [-w + w * w / 6.0 - w * w * w / 96.0, diagonal],
    ]
}

#[test]
fn g_is_the_special_form_worked_by_hand() {
    let m = nystrom4();
    for h in [0.1, 0.5, 1.0, 2.0, 2.5] {
        let g = amplification_matrix(&m, h, 0.0).unwrap();
        let expected = g_by_hand(h);
        for i in 0..2 {
            for j in 0..2 {
                assert!((g[i][j] - expected[i][j]).abs() < 1e-14, "H = {h}: g{i}{j}");
            }
        }
        let w = h * h;
        let (tr, det) = (g[0][0] + g[1][1], g[0][0] * g[1][1] - g[0][1] * g[1][0]);
        assert!((tr - (2.0 - w + w * w / 12.0)).abs() < 1e-14, "H = {h}: tr");
        assert!(
            (det - (1.0 - w * w * w / 288.0)).abs() < 1e-14,
            "H = {h}: det"
        );
    }
}

#[test]
fn stable_up_to_where_one_plus_trace_plus_det_vanishes() {
    // det < 1 throughout, so the pair leaves the unit disc through −1:
    // 1 + tr + det = 4 − w + w²/12 − w³/288 = 0.
    let edge = root(
        |h| {
            let w = h * h;
            4.0 - w + w * w / 12.0 - w * w * w / 288.0
        },
        2.0,
        3.0,
    );
    let m = nystrom4();
    let l = limits(&m, &LimitOptions::default())
        .omega_stable
        .value()
        .unwrap();
    assert!((l - edge).abs() < 1e-9 * edge, "{l} against {edge}");
    let class = |h: f64| spectrum(&m, h, 0.0).unwrap().class;
    assert_ne!(class(edge * (1.0 - 1e-6)), Class::Unstable);
    assert_eq!(class(edge * (1.0 + 1e-6)), Class::Unstable);
}

#[test]
fn phase_lag_and_dissipation_are_one_over_320_and_576() {
    // From G: cos θ = tr/(2√det) and ρ = √det = 1 − H⁶/576 + …; the series
    // of θ gives H − θ = H⁵/320 + ….
    let d = dispersion(&nystrom4()).unwrap();
    assert_eq!(
        (d.dispersion_order, d.dissipation_order),
        (Some(4), Some(5))
    );
    assert!(
        (d.dispersion_constant.unwrap() * 320.0 - 1.0).abs() < 1e-7,
        "{d:?}"
    );
    assert!(
        (d.dissipation_constant.unwrap() * 576.0 - 1.0).abs() < 1e-7,
        "{d:?}"
    );
}

#[test]
fn three_evaluations_without_velocity_four_with() {
    let m = nystrom4();
    assert_eq!(cost_per_step(&m, 0.5, 0.0), (3, 0));
    assert_eq!(cost_per_step(&m, 0.5, 0.1), (4, 0));
}

#[test]
fn fourth_order_in_the_general_form_and_on_the_orbit() {
    // On a damped oscillator every stage velocity is read: the general form
    // is fourth order there as well.
    let m = nystrom4();
    for d in [0.0, 0.5] {
        let order = BuiltinScene::Oscillator(Oscillator::new(1.0, d))
            .convergence(&m)
            .order
            .unwrap();
        assert!((order - 4.0).abs() < 0.1, "D = {d}: order {order}");
    }
    let outcomes = check(&m, &Expect::declared(&m), &CheckOptions::default());
    assert!(outcomes.iter().all(|o| o.pass), "{outcomes:?}");
    // And a fifth-order claim is refused.
    let o = check(&m, &[Expect::NonlinearOrder(5.0)], &CheckOptions::default());
    assert!(!o[0].pass, "{o:?}");
}
