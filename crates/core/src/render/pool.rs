//! A fixed pool of worker threads that runs one indexed job at a time:
//! `run(n, f)` calls `f(0) … f(n−1)` on the workers and the caller and
//! returns when all are done. Tasks are handed out by an atomic counter.
//!
//! It exists because `render` must not allocate per frame: spawning scoped
//! threads allocates, and general-purpose pools allocate queue blocks. Here
//! a job is a pointer to a closure on the caller's stack, published under a
//! mutex; `run` waits until every worker has let go of it before returning,
//! which is what makes lending the pointer sound. Mutex and Condvar do not
//! allocate.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;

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

struct Shared {
    state: Mutex<State>,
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
            self.shared.start.notify_all();
        }
        let mine = catch_unwind(AssertUnwindSafe(|| unsafe { drain(job) }));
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

/// Mutable access to disjoint elements of a slice from parallel tasks.
pub(crate) struct Shards<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: callers of `get`/`range` promise disjoint access per task.
unsafe impl<T: Send> Sync for Shards<T> {}
unsafe impl<T: Send> Send for Shards<T> {}

impl<T> Shards<T> {
    pub(crate) fn new(slice: &mut [T]) -> Self {
        Self {
            ptr: slice.as_mut_ptr(),
            len: slice.len(),
        }
    }

    /// The elements `start..end`.
    ///
    /// # Safety
    /// No other live reference may overlap the range, and the slice given
    /// to [`Shards::new`] must outlive the result.
    #[allow(clippy::mut_from_ref)]
    pub(crate) unsafe fn range(&self, start: usize, end: usize) -> &mut [T] {
        assert!(start <= end && end <= self.len, "shard out of range");
        // SAFETY: in bounds; exclusivity is the caller's promise.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), end - start) }
    }
}
