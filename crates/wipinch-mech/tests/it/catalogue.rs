//! The embedded catalogue and user fabric files.

use wipinch_mech::units::{Cm, GfCmPerCm, Mm, Mu};
use wipinch_mech::{Catalogue, Error};

#[test]
fn embedded_catalogue_has_every_specimen_of_spec_section_3() {
    let cat = Catalogue::embedded();
    let names: Vec<_> = cat.specimens().iter().map(|s| s.fabric.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "handkerchief",
            "cotton-a",
            "cotton-b",
            "polyester",
            "kes-cotton",
            "kes-paper",
            "kes-film"
        ]
    );
    let h = cat.get("handkerchief").unwrap();
    assert_eq!((h.mu1_pad, h.mu2_floor, h.fabric.width), (Mu(2.07), Mu(1.07), Cm(3.0)));
    assert_eq!(h.fabric.kes_friction, Some(Mu(0.22)));
    for n in ["cotton-a", "cotton-b", "polyester"] {
        assert_eq!(cat.get(n).unwrap().fabric.width, Cm(2.0));
    }
    // Table 4: the KES coefficient is used as μ2.
    for n in ["kes-cotton", "kes-paper", "kes-film"] {
        let s = cat.get(n).unwrap();
        assert_eq!(Some(s.mu2_floor), s.fabric.kes_friction);
    }
}

const ONE: &str = r#"
[[fabric]]
name = "denim"
areal_weight_g_per_cm2 = 0.035
bending_rigidity_gf_cm2_per_cm = 0.4
width_cm = 2.5
mu2_floor = 0.6
thickness_mm = 0.8
"#;

#[test]
fn user_fabric_file_loads_with_defaults() {
    let cat = Catalogue::from_toml(ONE, Some("denim.toml")).unwrap();
    let d = cat.get("denim").unwrap();
    assert_eq!(d.mu1_pad, wipinch_mech::fabric::DEFAULT_MU1_PAD);
    assert_eq!(d.fabric.thickness, Some(Mm(0.8)));
    assert_eq!(d.fabric.bending_hysteresis, None);
    // A measured KES-FB2 2HB is read, kept through a round trip, and validated by name.
    let with = ONE.replace(
        "thickness_mm = 0.8",
        "thickness_mm = 0.8\nbending_hysteresis_gf_cm_per_cm = 0.05",
    );
    let cat = Catalogue::from_toml(&with, None).unwrap();
    let d = cat.get("denim").unwrap();
    assert_eq!(d.fabric.bending_hysteresis, Some(GfCmPerCm(0.05)));
    let back: wipinch_mech::Specimen = toml::from_str(&toml::to_string(d).unwrap()).unwrap();
    assert_eq!(&back, d);
    for bad in ["0.0", "-0.05", "nan", "5000.0"] {
        let text = with.replace("= 0.05", &format!("= {bad}"));
        let err = Catalogue::from_toml(&text, None).unwrap_err().to_string();
        assert!(err.contains("bending_hysteresis_gf_cm_per_cm"), "{bad}: {err}");
    }
}

#[test]
fn unknown_keys_are_rejected_with_the_key_named() {
    let text = ONE.replace("mu2_floor", "mu2_flor");
    let err = Catalogue::from_toml(&text, Some("x.toml")).unwrap_err().to_string();
    assert!(err.contains("mu2_flor") && err.contains("x.toml"), "{err}");
}

#[test]
fn non_positive_values_are_rejected_with_the_field_named() {
    for (key, bad) in [("width_cm = 2.5", "width_cm = 0.0"), ("mu2_floor = 0.6", "mu2_floor = -1")]
    {
        let err = Catalogue::from_toml(&ONE.replace(key, bad), None).unwrap_err();
        let field = bad.split(' ').next().unwrap();
        assert!(matches!(&err, Error::OutOfRange(o) if o.field.contains(field)), "{err}");
    }
    let nan = ONE.replace("width_cm = 2.5", "width_cm = nan");
    assert!(Catalogue::from_toml(&nan, None).is_err());
}

#[test]
fn duplicate_names_are_rejected() {
    let two = format!("{ONE}\n{ONE}");
    assert!(matches!(Catalogue::from_toml(&two, None), Err(Error::DuplicateFabric { .. })));
}

#[test]
fn unknown_name_suggests_the_nearest() {
    let err = Catalogue::embedded().get("coton-a").unwrap_err();
    match &err {
        Error::UnknownFabric { suggestions, .. } => assert_eq!(suggestions, &["cotton-a"]),
        e => panic!("{e}"),
    }
    assert!(err.to_string().contains("did you mean cotton-a"));
}
