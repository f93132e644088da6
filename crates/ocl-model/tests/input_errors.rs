//! Bad input gives an error naming the field and its range, never a panic.

use panhead_ocl_model::{Catenary, CatenaryConfig, OclError};

fn field_of(err: OclError) -> String {
    match err {
        OclError::InvalidParameter { field, .. } | OclError::WrongLength { field, .. } => field,
        other => panic!("unexpected error {other}"),
    }
}

fn build_error(edit: impl FnOnce(&mut CatenaryConfig)) -> OclError {
    let mut c = CatenaryConfig::default();
    c.geometry.spans = 3;
    edit(&mut c);
    Catenary::new(&c).expect_err("configuration must be rejected")
}

#[test]
fn negative_tension() {
    let e = build_error(|c| c.contact_wire.tension = -22_000.0);
    assert!(e.to_string().contains("contact_wire.tension") && e.to_string().contains("> 0"));
    assert_eq!(field_of(e), "contact_wire.tension");
}

#[test]
fn zero_spans() {
    assert_eq!(
        field_of(build_error(|c| c.geometry.spans = 0)),
        "geometry.spans"
    );
}

#[test]
fn dropper_outside_the_span() {
    let e = build_error(|c| c.geometry.dropper_positions[8] = 56.0);
    assert!(e.to_string().contains("inside the span"), "{e}");
    assert_eq!(field_of(e), "geometry.dropper_positions[8]");
    let e = build_error(|c| c.geometry.dropper_positions[3] = 1.0);
    assert_eq!(field_of(e), "geometry.dropper_positions[3]");
}

#[test]
fn nan_values() {
    assert_eq!(
        field_of(build_error(|c| c.messenger_wire.linear_mass = f64::NAN)),
        "messenger_wire.linear_mass"
    );
    assert_eq!(
        field_of(build_error(|c| c.geometry.presag = f64::NAN)),
        "geometry.presag"
    );
    assert_eq!(
        field_of(build_error(|c| c.support.stiffness = f64::INFINITY)),
        "support.stiffness"
    );
}

#[test]
fn unknown_config_key_and_bad_types() {
    let e = CatenaryConfig::from_toml_str("[contact_wire]\ntension = 2e4\nlinear_mass = 1.35\nbending_stiffness = 195\ncolour = 'red'\n")
        .unwrap_err();
    assert!(
        matches!(e, OclError::Parse(_)) && e.to_string().contains("colour"),
        "{e}"
    );
    let e = CatenaryConfig::from_toml_str("[geometry]\nspans = 'ten'\n").unwrap_err();
    assert!(e.to_string().contains("spans"), "{e}");
    let e = CatenaryConfig::from_toml_str("[mesh]\ncontact_wire_elements = 0\n").unwrap_err();
    assert_eq!(field_of(e), "mesh.contact_wire_elements");
}

#[test]
fn toml_round_trip_of_the_default() {
    let text = toml::to_string(&CatenaryConfig::default()).unwrap();
    assert_eq!(
        CatenaryConfig::from_toml_str(&text).unwrap(),
        CatenaryConfig::default()
    );
    // Partial documents take defaults for the rest.
    let c = CatenaryConfig::from_toml_str("gravity = 9.8\n[geometry]\nspans = 4\n").unwrap();
    assert_eq!(c.geometry.spans, 4);
    assert_eq!(c.geometry.span_length, 55.0);
}

#[test]
fn positions_outside_the_line_and_bad_forces() {
    let mut c = CatenaryConfig::default();
    c.geometry.spans = 2;
    let cat = Catenary::new(&c).unwrap();
    assert!(matches!(
        cat.cw_point(-1.0),
        Err(OclError::OutsideLine { .. })
    ));
    assert!(matches!(
        cat.cw_point(f64::NAN),
        Err(OclError::OutsideLine { .. })
    ));
    assert!(matches!(
        cat.elasticity(200.0, 100.0),
        Err(OclError::OutsideLine { .. })
    ));
    assert_eq!(field_of(cat.elasticity(50.0, 0.0).unwrap_err()), "force");
    assert_eq!(
        field_of(cat.elasticity(50.0, f64::NAN).unwrap_err()),
        "force"
    );
    assert!(matches!(
        cat.solve_static(&[1.0; 3]),
        Err(OclError::WrongLength { .. })
    ));
}

#[test]
fn a_partial_wire_table_keeps_that_wires_other_defaults() {
    // Once present, a table need not repeat every key: the rest keep their defaults, the
    // contact wire's for the contact wire and the messenger wire's for the messenger wire.
    let d = CatenaryConfig::default();
    let c = CatenaryConfig::from_toml_str(
        "[contact_wire]\ntension = 25000.0\n[messenger_wire]\nlinear_mass = 1.1\n",
    )
    .unwrap();
    assert_eq!(c.contact_wire.tension, 25_000.0);
    assert_eq!(c.contact_wire.linear_mass, d.contact_wire.linear_mass);
    assert_eq!(
        c.contact_wire.bending_stiffness,
        d.contact_wire.bending_stiffness
    );
    assert_eq!(c.messenger_wire.linear_mass, 1.1);
    assert_eq!(c.messenger_wire.tension, d.messenger_wire.tension);
    assert_ne!(d.contact_wire.tension, d.messenger_wire.tension);
    // Unknown keys are still refused.
    let e = CatenaryConfig::from_toml_str("[contact_wire]\ntensoin = 1.0\n").unwrap_err();
    assert!(e.to_string().contains("tensoin"), "{e}");
}
