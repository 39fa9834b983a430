//! Scene files: any text either fails with an error or gives a scene that
//! writes out and reads back equal (the writer agrees with the reader).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use txtmp_core::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let base = Path::new("/nonexistent-fuzz-base");
    if let Ok(scene) = Scene::from_toml(text, Path::new("fuzz.toml"), base) {
        if let Ok(written) = scene.to_toml(base) {
            let back = Scene::from_toml(&written, Path::new("written.toml"), base)
                .unwrap_or_else(|e| panic!("written scene does not read back: {e}\n{written}"));
            assert_eq!(back, scene, "{written}");
        }
    }
});
