//! Property tests of the configuration boundary: no text makes parsing panic, and a
//! configuration that passes validation builds or fails with an error, never a panic.

use panhead_ocl_model::{Catenary, CatenaryConfig, InstallationConfig};
use proptest::prelude::*;

/// A TOML number as the user might write it (including the extremes and non-finite ones).
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        (-1e6f64..1e6).prop_map(|v| format!("{v:?}")),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn any_text_parses_or_is_an_error(text in "\\PC{0,200}") {
        let _ = CatenaryConfig::from_toml_str(&text);
        let _ = toml::from_str::<InstallationConfig>(&text);
    }

    #[test]
    fn any_values_validate_and_build_or_are_errors(
        spans in 0usize..5,
        span_length in number(),
        tension in number(),
        mass in number(),
        presag in number(),
        elements in 0usize..6,
        gravity in number(),
    ) {
        let text = format!(
            "gravity = {gravity}\n[geometry]\nspans = {spans}\nspan_length = {span_length}\n\
             presag = {presag}\n[contact_wire]\ntension = {tension}\nlinear_mass = {mass}\n\
             [mesh]\ncontact_wire_elements = {elements}\n"
        );
        if let Ok(config) = CatenaryConfig::from_toml_str(&text) {
            // Small lines only: the work is bounded by validation, but a test is not the
            // place to spend it.
            if config.geometry.span_length <= 200.0 {
                let _ = Catenary::new(&config);
            }
        }
    }
}
