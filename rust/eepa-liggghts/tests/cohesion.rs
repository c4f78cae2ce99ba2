//! LIGGGHTS' cohesion models and the plugin: the plugin registers `model eepa` (and the
//! `edem` rolling models) with cohesion off only, so `model eepa ... cohesion sjkr` stops
//! LIGGGHTS + eepa, and eepa-dem refuses it too (a model exists in both engines or in
//! neither); LIGGGHTS' own models with cohesion run in eepa-dem bit for bit
//! (eepa-dem's tests/liggghts_hooke_cohesion.rs).

mod common;

use common::*;

fn collision(cohesion: &str, rolling: &str) -> impl Fn(&std::path::Path) -> String {
    let (cohesion, rolling) = (cohesion.to_string(), rolling.to_string());
    move |d| {
        let materials = format!("{EEPA}\nfix m13 all property/global cohesionEnergyDensity peratomtypepair 1 20000");
        two_spheres(d, &format!("model eepa tangential history {cohesion} rolling_friction {rolling}"), &materials, 0.00099, 0.05, 3000)
    }
}

#[test]
fn cohesion_on_the_paper_law_stops_both_engines() {
    for (cohesion, rolling) in [("cohesion sjkr", "edem"), ("cohesion sjkr2", "cdt")] {
        let dir = tempfile::tempdir().unwrap();
        let deck = collision(cohesion, rolling)(&dir.path().join("dump"));
        let out = liggghts(dir.path(), &deck, 1);
        assert!(!out.status.success(), "LIGGGHTS + eepa accepted {cohesion}");
        let log = log_of(dir.path());
        assert!(log.contains(&format!("model eepa tangential history {cohesion} rolling_friction {rolling}")) && log.contains("is not a registered combination"), "{log}");
        assert!(!eepa_dem(dir.path(), &deck), "eepa-dem accepted {cohesion} with model eepa");
    }
    // The same deck without cohesion runs alike in both.
    assert_engines_agree("eepa, cohesion off", collision("cohesion off", "edem"));
}
