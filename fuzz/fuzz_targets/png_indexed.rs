//! Indexed PNG: any bytes either fail with an error, are not indexed, or
//! give an image that encodes and decodes back equal.
#![no_main]

use libfuzzer_sys::fuzz_target;
use txtmp_core::colormap::{from_png, to_png};

fuzz_target!(|data: &[u8]| {
    if let Ok(Some(img)) = from_png(data) {
        let png = to_png(&img).expect("a read image writes");
        let back = from_png(&png)
            .expect("a written PNG reads")
            .expect("indexed");
        assert_eq!(back.index(), img.index());
        assert_eq!(back.clut, img.clut);
    }
});
