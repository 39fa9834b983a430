//! The machine a report was measured on: the CPU's name and, on x86-64,
//! its family and model from CPUID (a VM often shows only "AMD EPYC" or
//! "Intel Xeon", which says little of the microarchitecture), and how
//! many logical CPUs the process may use.

/// One line naming the CPU, e.g. "AMD EPYC (x86 family 0x17 model 0x1),
/// 2 logical CPUs".
pub fn describe() -> String {
    let name = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| model_name(&text))
        .unwrap_or_else(|| "an unnamed CPU".to_owned());
    let cpus = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    match family_model() {
        Some((family, model)) => {
            format!("{name} (x86 family {family:#x} model {model:#x}), {cpus} logical CPUs")
        }
        None => format!("{name}, {cpus} logical CPUs"),
    }
}

/// The first "model name" of a `/proc/cpuinfo` text, trimmed; `None` if
/// there is none or it is empty.
fn model_name(cpuinfo: &str) -> Option<String> {
    cpuinfo.lines().find_map(|line| {
        let (key, value) = line.split_once(':')?;
        let value = value.trim();
        (key.trim() == "model name" && !value.is_empty()).then(|| value.to_owned())
    })
}

/// The display family and model of CPUID leaf 1's EAX, as the vendors
/// define them: the extended family is added when the base family is
/// 0xf, the extended model prefixed when it is 0x6 or 0xf.
fn decode_version(eax: u32) -> (u32, u32) {
    let (base_family, base_model) = ((eax >> 8) & 0xf, (eax >> 4) & 0xf);
    let family = if base_family == 0xf {
        base_family + ((eax >> 20) & 0xff)
    } else {
        base_family
    };
    let model = if base_family == 0x6 || base_family == 0xf {
        ((eax >> 16) & 0xf) << 4 | base_model
    } else {
        base_model
    };
    (family, model)
}

#[cfg(target_arch = "x86_64")]
fn family_model() -> Option<(u32, u32)> {
    Some(decode_version(std::arch::x86_64::__cpuid(1).eax))
}

#[cfg(not(target_arch = "x86_64"))]
fn family_model() -> Option<(u32, u32)> {
    None
}

#[cfg(test)]
mod tests {
    use super::{decode_version, model_name};

    #[test]
    fn model_name_is_the_first_non_empty_one() {
        let text = "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel\t\t: 1\n\
                    model name\t: AMD EPYC\nflags\t\t: fpu\n\nprocessor\t: 1\n\
                    model name\t: Other\n";
        assert_eq!(model_name(text).as_deref(), Some("AMD EPYC"));
        assert_eq!(
            model_name("model name\t:   \nmodel name: X 1 \n").as_deref(),
            Some("X 1")
        );
        assert_eq!(model_name("processor : 0\nmodel : 1\n"), None);
    }

    /// Known signatures: AMD Zen 1 (EPYC 7001, 0x00800f12), Intel Ice
    /// Lake server (0x000606a6), Zen 3 (0x00a00f11), and a pre-0xf
    /// family whose extended fields must be ignored.
    #[test]
    fn cpuid_signatures_decode_to_family_and_model() {
        assert_eq!(decode_version(0x0080_0f12), (0x17, 0x1));
        assert_eq!(decode_version(0x0006_06a6), (0x6, 0x6a));
        assert_eq!(decode_version(0x00a0_0f11), (0x19, 0x1));
        assert_eq!(decode_version(0x0ff0_0521), (0x5, 0x2));
    }
}
