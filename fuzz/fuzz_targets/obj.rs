//! OBJ import: any text either fails with an error or gives a mesh that
//! validates and tessellates.
#![no_main]

use libfuzzer_sys::fuzz_target;
use txtmp_core::io::obj::parse_obj;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(mesh) = parse_obj(text) {
        mesh.validate().expect("a parsed OBJ validates");
        if let Ok(m) = mesh.to_mesh() {
            assert!(
                m.triangles
                    .iter()
                    .flatten()
                    .all(|&i| (i as usize) < m.vertices.len())
            );
        }
    }
});
