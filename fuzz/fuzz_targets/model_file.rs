//! Model files (`.txm`): any text either fails with an error or gives a
//! model whose own text reads back equal.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use txtmp_core::io::model_file::{model_text, parse_model_str};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let base = Path::new("/nonexistent-fuzz-base");
    if let Ok(model) = parse_model_str(text, Path::new("fuzz.txm"), base) {
        let written = model_text(&model);
        let back = parse_model_str(&written, Path::new("written.txm"), base)
            .unwrap_or_else(|e| panic!("written model does not read back: {e}\n{written}"));
        assert_eq!(back, model);
    }
});
