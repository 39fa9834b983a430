//! The thesis's indexed image (`.txi`): any bytes either fail with an
//! error or give an image whose own bytes are the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use txtmp_core::colormap::{from_bytes, to_bytes};

fuzz_target!(|data: &[u8]| {
    if let Ok(img) = from_bytes(data) {
        assert!(img.check_readable().is_ok());
        let mut written = to_bytes(&img);
        // The reserved header word is not kept.
        written[10..12].copy_from_slice(&data[10..12]);
        assert_eq!(written, data);
    }
});
