//! Which normal force bounds sliding and rolling (`model eepa`'s `eepaFrictionLimit` and
//! `eepaRepulsiveFriction`), in Debian's LIGGGHTS + eepa against eepa-dem, bit for bit: two
//! spinning spheres with the paper's law collide obliquely, load, unload onto the adhesive
//! branch (where Fn pulls) and part; each setting changes the outcome and both engines give
//! the same bytes. Both settings on at once stop LIGGGHTS with the message eepa-dem gives.

mod common;

use common::*;

fn collision<'a>(setting: &'a str, rolling: &'a str) -> impl Fn(&std::path::Path) -> String + 'a {
    move |d| two_spheres(d, &format!("model eepa tangential history rolling_friction {rolling} {setting}"), EEPA, 0.00099, 0.05, 3000)
}

#[test]
fn each_friction_limit_acts_alike_in_both_engines() {
    for rolling in ["edem", "edem/implicit"] {
        let coulomb = assert_engines_agree(&format!("{rolling}, Coulomb"), collision("", rolling));
        let eepa = assert_engines_agree(&format!("{rolling}, eepaFrictionLimit on"), collision("eepaFrictionLimit on", rolling));
        let repulsive =
            assert_engines_agree(&format!("{rolling}, eepaRepulsiveFriction on"), collision("eepaRepulsiveFriction on", rolling));
        assert_ne!(coulomb, repulsive, "{rolling}: eepaRepulsiveFriction on changed nothing");
        assert_ne!(coulomb, eepa, "{rolling}: eepaFrictionLimit on changed nothing");
        assert_ne!(eepa, repulsive, "{rolling}");
        let off = assert_engines_agree(&format!("{rolling}, both off"), collision("eepaFrictionLimit off eepaRepulsiveFriction off", rolling));
        assert_eq!(coulomb, off, "{rolling}: the defaults are off");
    }
}

#[test]
fn both_limits_at_once_stop_liggghts_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let deck = collision("eepaFrictionLimit on eepaRepulsiveFriction on", "edem")(&dir.path().join("dump"));
    let out = liggghts(dir.path(), &deck, 1);
    assert!(!out.status.success(), "LIGGGHTS accepted both limits");
    let log = log_of(dir.path());
    assert!(log.contains("'eepaFrictionLimit on' and 'eepaRepulsiveFriction on' are alternatives"), "{log}");
}
