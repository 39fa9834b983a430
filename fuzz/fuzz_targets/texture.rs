//! Texture loading: PNG/JPEG (by content), OpenEXR and `.txi`, chosen by
//! the first byte; any bytes either fail with an error or give a texture
//! within the size limit.
#![no_main]

use libfuzzer_sys::fuzz_target;
use txtmp_core::limits::MAX_TEXTURE_SIDE;
use txtmp_core::texture::Texture;

fuzz_target!(|data: &[u8]| {
    let Some((&which, bytes)) = data.split_first() else {
        return;
    };
    let ext = ["png", "exr", "txi"][usize::from(which % 3)];
    if let Ok(t) = Texture::decode(bytes.to_vec(), ext) {
        assert!((1..=MAX_TEXTURE_SIDE).contains(&t.width()));
        assert!((1..=MAX_TEXTURE_SIDE).contains(&t.height()));
    }
});
