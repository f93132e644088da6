//! Property tests of the pantograph configurations: no text makes parsing panic, and a
//! parsed configuration builds or fails with an error.

use panhead_pantograph::{FlexibleConfig, FlexiblePantograph, LumpedConfig};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn any_text_parses_or_is_an_error(text in "\\PC{0,200}") {
        let _ = FlexibleConfig::from_toml_str(&text);
        let _ = toml::from_str::<LumpedConfig>(&text);
    }

    #[test]
    fn any_section_builds_or_is_an_error(
        height in prop_oneof![any::<f64>(), 0.0f64..0.05],
        density in prop_oneof![any::<f64>(), 0.0f64..1e4],
        elements in 0usize..40,
    ) {
        let text = format!(
            "[strip]\nband_elements = {elements}\n[strip.graphite]\nheight = {height:?}\ndensity = {density:?}\n"
        );
        if let Ok(c) = FlexibleConfig::from_toml_str(&text) {
            let _ = FlexiblePantograph::new(&c);
        }
    }
}
