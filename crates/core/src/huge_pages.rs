//! Asks Linux to back a large, not yet touched buffer with transparent
//! huge pages (`madvise(MADV_HUGEPAGE)`), so that random reads over a
//! table of tens of MB miss the TLB far less. Only a hint: the contents
//! are unchanged, a refusal is ignored, and elsewhere it does nothing.

/// Buffers smaller than this span too few 2 MB pages to matter.
const MIN_BYTES: usize = 4 << 20;

/// Advises huge pages for the whole pages inside `v`. Call it before the
/// buffer is first written: the kernel picks the page size at the fault.
pub(crate) fn advise<T>(v: &mut [T]) {
    #[cfg(target_os = "linux")]
    {
        let bytes = size_of_val(v);
        // SAFETY: sysconf reads a constant of the system.
        let page = usize::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) }).unwrap_or(0);
        if bytes < MIN_BYTES || page == 0 {
            return;
        }
        let start = v.as_mut_ptr() as usize;
        let first = start.next_multiple_of(page);
        let end = (start + bytes) / page * page;
        if end > first {
            // SAFETY: [first, end) lies inside `v`'s allocation, which
            // stays mapped while `v` lives; MADV_HUGEPAGE changes neither
            // contents nor protection. Its result is deliberately unused:
            // without THP the advice is refused and nothing changes.
            unsafe {
                libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::{MIN_BYTES, advise};

    /// The VmFlags of the mapping holding `addr`, from /proc/self/smaps.
    fn flags_at(addr: usize) -> Option<String> {
        let smaps = std::fs::read_to_string("/proc/self/smaps").ok()?;
        let mut inside = false;
        for line in smaps.lines() {
            let range = line.split_whitespace().next().unwrap_or("");
            if let Some((a, b)) = range.split_once('-')
                && let (Ok(a), Ok(b)) = (usize::from_str_radix(a, 16), usize::from_str_radix(b, 16))
            {
                inside = (a..b).contains(&addr);
            } else if inside && let Some(f) = line.strip_prefix("VmFlags:") {
                return Some(f.to_owned());
            }
        }
        None
    }

    #[test]
    fn large_buffers_are_advised_and_keep_their_contents() {
        let thp = std::fs::read_to_string("/sys/kernel/mm/transparent_hugepage/enabled");
        if thp.is_err() || thp.is_ok_and(|s| s.contains("[never]")) {
            // No transparent huge pages here: the kernel refuses the advice.
            return;
        }
        let mut big = vec![7u32; 3 * MIN_BYTES / 4];
        let mut small = vec![7u32; 1024];
        advise(&mut big);
        advise(&mut small);
        let at = |v: &[u32]| v.as_ptr() as usize + size_of_val(v) / 2;
        let flags = flags_at(at(&big)).expect("the buffer's mapping in smaps");
        assert!(flags.split_whitespace().any(|f| f == "hg"), "{flags}");
        let flags = flags_at(at(&small)).expect("the buffer's mapping in smaps");
        assert!(!flags.split_whitespace().any(|f| f == "hg"), "{flags}");
        assert!(big.iter().chain(&small).all(|&v| v == 7));
    }
}
