//! Method spec strings.

use steplab::method::{Method, Newmark};

#[test]
fn every_builtin_name_parses_back_to_itself() {
    for m in Method::builtin() {
        assert_eq!(m.name().parse::<Method>().unwrap(), m);
    }
}

#[test]
fn newmark_parameters_take_decimals_and_fractions() {
    let m: Method = "newmark:beta=1/12,gamma=0.5".parse().unwrap();
    assert_eq!(
        m,
        Method::Newmark(Newmark {
            beta: 1.0 / 12.0,
            gamma: 0.5
        })
    );
    assert_eq!(
        m.name(),
        "fox-goodwin",
        "a named member is reported by its name"
    );
    let m: Method = " newmark: gamma = 0.6 , beta = 0.3 ".parse().unwrap();
    assert_eq!(
        m,
        Method::Newmark(Newmark {
            beta: 0.3,
            gamma: 0.6
        })
    );
    assert_eq!(m.name(), "newmark:beta=0.3,gamma=0.6");
    assert_eq!(m.name().parse::<Method>().unwrap(), m);
}

#[test]
fn bad_specs_say_what_is_known() {
    for (spec, says) in [
        ("rk5", "known methods are forward-euler"),
        ("newmark", "needs parameters"),
        ("newmark:beta=0.25", "missing parameter 'gamma'"),
        ("newmark:gamma=0.5", "missing parameter 'beta'"),
        (
            "newmark:beta=0.25,gamma=0.5,alpha=0",
            "known parameters are beta, gamma",
        ),
        ("newmark:beta=0.25,beta=0.3,gamma=0.5", "given twice"),
        ("newmark:beta=abc,gamma=0.5", "not a number"),
        ("newmark:beta=-1,gamma=0.5", "≥ 0"),
        ("newmark:beta=0.25,gamma=0", "must be > 0"),
        ("newmark:beta=1/0,gamma=0.5", "finite"),
        ("rk4:order=4", "takes no parameters"),
    ] {
        let err = spec.parse::<Method>().unwrap_err().to_string();
        assert!(err.contains(says), "{spec}: {err}");
    }
}
