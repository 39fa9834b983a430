//! A fixed pool of worker threads that runs one indexed job at a time:
//! `run(n, f)` calls `f(0) … f(n−1)` on the workers and the caller and
//! returns when all are done. Tasks are handed out by an atomic counter.
//!
//! It exists because `render` must not allocate per frame: spawning scoped
//! threads allocates, and general-purpose pools allocate queue blocks. Here
//! a job is a pointer to a closure on the caller's stack, published under a
//! mutex; `run` waits until every worker has let go of it before returning,
//! which is what makes lending the pointer sound. Mutex and Condvar do not
//! allocate. Between jobs a thread spins for up to [`SPIN`] before it
//! sleeps: a frame's phases follow one another within microseconds, and
//! a sleeping thread took 30–60 µs to wake here (a VM's vCPU).

use std::marker::PhantomData;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The job lent to the workers: valid until `run` returns.
#[derive(Clone, Copy)]
struct Job {
    task: *const (dyn Fn(usize) + Sync + 'static),
    next: *const AtomicUsize,
    count: usize,
}

// SAFETY: the pointers are only dereferenced while `run` keeps the closure
// and counter alive (it waits for `busy == 0`), and the closure is `Sync`.
unsafe impl Send for Job {}

struct State {
    generation: u64,
    job: Option<Job>,
    busy: usize,
    panicked: bool,
    shutdown: bool,
}

/// How long a thread that waits for the next job, or for the workers to
/// finish one, watches for it before sleeping.
const SPIN: Duration = Duration::from_micros(100);

/// Spins while `waiting()` holds, for up to [`SPIN`]; the mutex path
/// decides after it either way.
fn spin_while(waiting: impl Fn() -> bool) {
    let start = Instant::now();
    while waiting() && start.elapsed() < SPIN {
        for _ in 0..64 {
            std::hint::spin_loop();
        }
    }
}

struct Shared {
    state: Mutex<State>,
    /// `State::generation` and `State::busy` as written last (under the
    /// lock), for the spinning threads to watch without it.
    published: AtomicU64,
    running: AtomicUsize,
    start: Condvar,
    done: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// Worker threads plus the calling thread.
pub(crate) struct Pool {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
}

/// Runs tasks from `job` until the counter passes its count.
///
/// # Safety
/// `job`'s pointers must be valid for the duration of the call.
unsafe fn drain(job: Job) {
    // SAFETY: guaranteed by the caller.
    let (task, next) = unsafe { (&*job.task, &*job.next) };
    loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        if i >= job.count {
            break;
        }
        task(i);
    }
}

impl Pool {
    /// A pool that runs jobs on `threads` threads in all (at least 1: the
    /// caller); `threads − 1` workers are spawned.
    pub(crate) fn new(threads: usize) -> Self {
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                generation: 0,
                job: None,
                busy: 0,
                panicked: false,
                shutdown: false,
            }),
            start: Condvar::new(),
            done: Condvar::new(),
            published: AtomicU64::new(0),
            running: AtomicUsize::new(0),
        });
        let workers = (1..threads.max(1))
            .map(|_| {
                let shared = Arc::clone(&shared);
                std::thread::spawn(move || worker(&shared))
            })
            .collect();
        Self { shared, workers }
    }

    /// Threads that run a job, the caller included.
    pub(crate) fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Calls `task(i)` for every i in `0..count`, spread over the pool.
    ///
    /// # Panics
    /// If a task panicked (after every thread has stopped using it).
    pub(crate) fn run(&self, count: usize, task: &(dyn Fn(usize) + Sync)) {
        if self.workers.is_empty() || count <= 1 {
            (0..count).for_each(task);
            return;
        }
        let next = AtomicUsize::new(0);
        // SAFETY of the lend: erase the closure's lifetime; we wait below
        // until no worker holds the job before `task` and `next` go away.
        let task_ptr: *const (dyn Fn(usize) + Sync + 'static) = unsafe {
            std::mem::transmute::<&(dyn Fn(usize) + Sync), &'static (dyn Fn(usize) + Sync)>(task)
        };
        let job = Job {
            task: task_ptr,
            next: &raw const next,
            count,
        };
        {
            let mut s = self.shared.lock();
            s.job = Some(job);
            s.generation = s.generation.wrapping_add(1);
            s.busy = self.workers.len();
            self.shared.running.store(s.busy, Ordering::Release);
            self.shared.published.store(s.generation, Ordering::Release);
            self.shared.start.notify_all();
        }
        let mine = catch_unwind(AssertUnwindSafe(|| unsafe { drain(job) }));
        spin_while(|| self.shared.running.load(Ordering::Acquire) > 0);
        let mut s = self.shared.lock();
        while s.busy > 0 {
            s = self
                .shared
                .done
                .wait(s)
                .unwrap_or_else(std::sync::PoisonError::into_inner);
        }
        s.job = None;
        let theirs = std::mem::take(&mut s.panicked);
        drop(s);
        if let Err(p) = mine {
            std::panic::resume_unwind(p);
        }
        assert!(!theirs, "a render task panicked");
    }
}

fn worker(shared: &Shared) {
    let mut seen = 0u64;
    loop {
        spin_while(|| shared.published.load(Ordering::Acquire) == seen);
        let job = {
            let mut s = shared.lock();
            while s.generation == seen && !s.shutdown {
                s = shared
                    .start
                    .wait(s)
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
            }
            if s.shutdown {
                return;
            }
            seen = s.generation;
            s.job
        };
        // SAFETY: `run` keeps the job alive until `busy` drops to 0 below.
        let ok =
            job.is_none_or(|job| catch_unwind(AssertUnwindSafe(|| unsafe { drain(job) })).is_ok());
        let mut s = shared.lock();
        s.panicked |= !ok;
        s.busy -= 1;
        shared.running.store(s.busy, Ordering::Release);
        if s.busy == 0 {
            shared.done.notify_all();
        }
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        self.shared.lock().shutdown = true;
        self.shared.start.notify_all();
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// A mutable slice cut into numbered chunks of `size` elements (the last
/// shorter, those past the end empty), for [`Pool::for_each_chunk_mut`].
pub(crate) struct Cut<'a, T> {
    ptr: *mut T,
    len: usize,
    size: usize,
    _slice: PhantomData<&'a mut [T]>,
}

// SAFETY: a `Cut` hands out disjoint chunks of a `&mut [T]` to tasks on
// other threads, as `split_at_mut` would: sound for `T: Send`.
unsafe impl<T: Send> Sync for Cut<'_, T> {}
// SAFETY: as above; it owns the unique borrow of the slice.
unsafe impl<T: Send> Send for Cut<'_, T> {}

impl<'a, T> Cut<'a, T> {
    /// `slice` in chunks of `size` elements (at least 1).
    pub(crate) fn new(slice: &'a mut [T], size: usize) -> Self {
        Self {
            ptr: slice.as_mut_ptr(),
            len: slice.len(),
            size: size.max(1),
            _slice: PhantomData,
        }
    }
}

/// Slices cut alike into numbered chunks: one [`Cut`], or three (the
/// band phase's colour, depth and coverage).
pub(crate) trait Chunks: Sync {
    /// Chunk i of each slice.
    type Chunk;

    /// Chunk `i`.
    ///
    /// # Safety
    /// No index may be taken twice while an earlier result lives.
    unsafe fn chunk(&self, i: usize) -> Self::Chunk;
}

impl<'a, T: Send> Chunks for Cut<'a, T> {
    type Chunk = &'a mut [T];

    unsafe fn chunk(&self, i: usize) -> &'a mut [T] {
        let start = i.saturating_mul(self.size).min(self.len);
        let end = start.saturating_add(self.size).min(self.len);
        // SAFETY: in bounds of the borrowed slice, which lives for 'a;
        // chunks of distinct indices are disjoint, and the caller takes
        // each index once.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), end - start) }
    }
}

impl<A: Chunks, B: Chunks, C: Chunks> Chunks for (A, B, C) {
    type Chunk = (A::Chunk, B::Chunk, C::Chunk);

    unsafe fn chunk(&self, i: usize) -> Self::Chunk {
        // SAFETY: the caller's promise, passed on.
        unsafe { (self.0.chunk(i), self.1.chunk(i), self.2.chunk(i)) }
    }
}

impl Pool {
    /// Calls `task(i, chunk i)` for every i in `0..count`, spread over the
    /// pool: a safe way for tasks to write disjoint parts of slices.
    ///
    /// # Panics
    /// As [`Pool::run`].
    pub(crate) fn for_each_chunk_mut<C: Chunks>(
        &self,
        count: usize,
        chunks: C,
        task: &(dyn Fn(usize, C::Chunk) + Sync),
    ) {
        // SAFETY: `run` calls each index of 0..count exactly once.
        self.run(count, &|i| task(i, unsafe { chunks.chunk(i) }));
    }
}

#[cfg(test)]
mod tests {
    //! Run under Miri too: `cargo +nightly miri test -p txtmp-core pool`.

    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::{Cut, Pool};

    #[test]
    fn pool_runs_every_task_once_on_every_thread_count() {
        for threads in 1..=3 {
            let pool = Pool::new(threads);
            for count in [0, 1, 2, 7] {
                let hits: Vec<AtomicUsize> = (0..count).map(|_| AtomicUsize::new(0)).collect();
                pool.run(count, &|i| {
                    hits[i].fetch_add(1, Ordering::Relaxed);
                });
                assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1));
            }
        }
    }

    #[test]
    fn pool_chunks_cover_each_slice_once() {
        let pool = Pool::new(3);
        let mut a = vec![0u32; 23];
        let mut b = vec![0u8; 46];
        let mut none: Vec<u16> = Vec::new();
        // Chunks of 5 and 10: five tasks, the last ones short, the sixth
        // past the end and empty.
        let cuts = (
            Cut::new(&mut a, 5),
            Cut::new(&mut b, 10),
            Cut::new(&mut none, 5),
        );
        pool.for_each_chunk_mut(6, cuts, &|i, (a, b, none)| {
            assert!(none.is_empty());
            for v in a.iter_mut() {
                *v += i as u32 + 1;
            }
            for v in b.iter_mut() {
                *v += i as u8 + 1;
            }
        });
        let want = |k: usize, size: usize| (k / size) as u32 + 1;
        assert!(a.iter().enumerate().all(|(k, &v)| v == want(k, 5)), "{a:?}");
        assert!(
            b.iter()
                .enumerate()
                .all(|(k, &v)| u32::from(v) == want(k, 10)),
            "{b:?}"
        );
    }

    #[test]
    fn pool_passes_a_task_panic_on_after_every_thread_stops() {
        let pool = Pool::new(2);
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.run(4, &|i| assert_ne!(i, 2, "task 2 fails"));
        }));
        assert!(result.is_err());
        // The pool still works after a panic.
        let n = AtomicUsize::new(0);
        pool.run(4, &|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(n.into_inner(), 4);
    }
}
