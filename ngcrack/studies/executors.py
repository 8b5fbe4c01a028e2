"""Where the points of a sweep run: ``concurrent.futures`` executors and their workers.

- :class:`InlineExecutor`: each point at submission, in the calling thread (the default);
- :func:`process_pool`: a local pool of ``spawn`` ed processes, each initialised by
  :func:`_init_worker` (signals left to the parent, NGSolve threads, exit with the parent);
- :func:`dask_executor`: a dask.distributed cluster (optional dependency).

:func:`ngcrack.studies.sweep.sweep` submits its points to one of them (or to any
``Executor`` given), keeping :func:`tasks_in_flight` of them pending, and stops its own
with :func:`shut_down`.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import os
import signal
import threading
import time

__all__ = ["InlineExecutor", "process_pool", "dask_executor", "sigint_blocked", "tasks_in_flight",
           "shut_down"]

class InlineExecutor(cf.Executor):
    """Runs each task at submission, in the calling thread (the default of :func:`ngcrack.studies.sweep.sweep`).

    Exceptions go into the future as in any executor; ``KeyboardInterrupt`` (and other
    ``BaseException`` s that are not ``Exception`` s) propagate from ``submit``.
    """

    _max_workers = 1

    def submit(self, fn, /, *args, **kwargs):
        future: cf.Future = cf.Future()
        future.set_running_or_notify_cancel()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:
            future.set_exception(exc)
        return future


@contextlib.contextmanager
def sigint_blocked(active: bool):
    """Block SIGINT and SIGTERM in this thread while our process pool may start workers: they
    inherit the blocked signals, so Ctrl-C (or SIGTERM) to the process group during their
    start-up (before :func:`_init_worker` ignores them) neither prints a KeyboardInterrupt
    traceback from a worker nor breaks the pool.  A signal meanwhile stays pending here and
    arrives when the block ends."""
    if not active or threading.current_thread() is not threading.main_thread() or \
            not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _exit_with_parent(parent: int) -> None:
    """End this worker once its parent has gone (killed with SIGKILL, say): its task
    queue never reports the end, so an idle worker would wait forever."""
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def _init_worker(threads: int, parent: int) -> None:
    """Process pool initializer: Ctrl-C and SIGTERM are the parent's business (it stops the
    workers itself, see :func:`shut_down`); NGSolve threads, quiet; exit with the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True,
                     name="ngcrack-parent-watch").start()
    import ngsolve

    ngsolve.SetNumThreads(threads)
    ngsolve.ngsglobals.msg_level = 0


def process_pool(workers: int, *, threads: int | None = None) -> cf.ProcessPoolExecutor:
    """A local process pool of ``workers`` processes (``spawn``: no fork of a threaded
    NGSolve), each with ``threads`` NGSolve threads (default: so that workers x
    threads <= os.cpu_count()).

    BLAS threads are limited by each solve (:data:`ngcrack.fem.solver.BLAS_THREADS`).  With
    ``spawn`` the main module of a script must be guarded by ``if __name__ == "__main__":``.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} must be an integer >= 1")
    cpus = os.cpu_count() or 1
    threads = threads if threads is not None else max(1, cpus // workers)
    return cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=_init_worker, initargs=(threads, os.getpid()))


def dask_executor(address: str, *, timeout: float = 10.0):
    """``(client, executor)`` for the dask.distributed scheduler at ``address``.

    Raises ``ImportError`` with the install command when dask is missing and
    ``ConnectionError`` when the scheduler cannot be reached.
    """
    try:
        from dask.distributed import Client
    except ImportError:
        raise ImportError("a dask scheduler needs dask.distributed, an optional dependency: "
                          "pip install 'ngcrack[dask]'") from None
    try:
        client = Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConnectionError(f"cannot connect to the dask scheduler {address!r} "
                              f"({' '.join(str(exc).split())})") from None
    return client, client.get_executor()


def tasks_in_flight(executor, client=None) -> int:
    """How many points to keep in flight: enough to keep every worker busy."""
    if client is not None:
        with contextlib.suppress(Exception):
            return max(2, 2 * sum(client.nthreads().values()))
    workers = getattr(executor, "_max_workers", None)
    if isinstance(executor, InlineExecutor):
        return 1
    if isinstance(workers, int) and workers > 0:
        return 2 * workers
    return 2 * (os.cpu_count() or 1)


def shut_down(executor, *, interrupted: bool) -> None:
    """Shut down an executor this module made; after Ctrl-C without waiting for running points."""
    if not interrupted:
        executor.shutdown(wait=True)
        return
    executor.shutdown(wait=False, cancel_futures=True)
    procs = getattr(executor, "_processes", None)  # a ProcessPoolExecutor's worker processes
    processes = list(procs.values()) if isinstance(procs, dict) else []
    for proc in processes:  # our own pool: its running points are abandoned
        with contextlib.suppress(Exception):
            proc.kill()  # the workers ignore SIGTERM (_init_worker)
    for proc in processes:
        with contextlib.suppress(Exception):
            proc.join(5)

