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

import ast
import concurrent.futures as cf
import contextlib
import inspect
import multiprocessing
import os
import signal
import sys
import threading
import time

__all__ = ["InlineExecutor", "process_pool", "dask_executor", "sigint_blocked", "tasks_in_flight",
           "shut_down", "unguarded_main", "WorkerPool", "pool_left_stuck"]

_STUCK: list[threading.Thread] = []
"""The manager threads of pools :func:`shut_down` abandoned that were still waiting on a result."""


class InlineExecutor(cf.Executor):
    """Runs each task at submission, in the calling thread (the default of :func:`ngcrack.studies.sweep.sweep`).

    Exceptions go into the future as in any executor; ``KeyboardInterrupt`` (and other
    ``BaseException`` s that are not ``Exception`` s) propagate from ``submit``.
    """

    max_workers = 1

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


class _TrackingSpawnContext(type(multiprocessing.get_context("spawn"))):  # type: ignore[misc]
    """multiprocessing's ``spawn`` context that keeps the processes it makes (its public
    ``Process`` factory), so that :func:`shut_down` can end a pool's workers."""

    def __init__(self):
        super().__init__()
        self.processes: list = []

    def Process(self, *args, **kwargs):  # multiprocessing's name
        proc = super().Process(*args, **kwargs)
        self.processes.append(proc)
        return proc


class WorkerPool(cf.ProcessPoolExecutor):
    """The process pool of :func:`process_pool`: a ``ProcessPoolExecutor`` that says its size
    (``max_workers``) and its worker processes (:meth:`processes`)."""

    def __init__(self, max_workers: int, *, initializer, initargs):
        self._context = _TrackingSpawnContext()
        self.max_workers = max_workers
        super().__init__(max_workers=max_workers, mp_context=self._context, initializer=initializer,
                         initargs=initargs)

    def processes(self) -> list:
        """The worker processes started so far that are still alive."""
        return [proc for proc in self._context.processes if proc.is_alive()]


def process_pool(workers: int, *, threads: int | None = None) -> WorkerPool:
    """A local process pool of ``workers`` processes (``spawn``: no fork of a threaded
    NGSolve), each with ``threads`` NGSolve threads (default: so that workers x
    threads <= os.cpu_count()).

    BLAS threads are limited by each solve (:data:`ngcrack.fem.solver.BLAS_THREADS`).  With
    ``spawn`` each worker imports the main module of a script again: a script that calls this
    outside ``if __name__ == "__main__":`` is refused with ``RuntimeError`` saying what to add
    (:func:`unguarded_main`), before any process starts.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} must be an integer >= 1")
    message = unguarded_main()
    if message is not None:
        raise RuntimeError(message)
    cpus = os.cpu_count() or 1
    threads = threads if threads is not None else max(1, cpus // workers)
    return WorkerPool(workers, initializer=_init_worker, initargs=(threads, os.getpid()))


def _is_main_guard(node) -> bool:
    """Whether the statement ``node`` is ``if __name__ == "__main__":`` (either side)."""
    if not isinstance(node, ast.If) or not isinstance(node.test, ast.Compare):
        return False
    test = node.test
    if len(test.ops) != 1 or not isinstance(test.ops[0], ast.Eq):
        return False
    sides = [test.left, test.comparators[0]]
    return any(isinstance(x, ast.Name) and x.id == "__name__" for x in sides) and \
        any(isinstance(x, ast.Constant) and x.value == "__main__" for x in sides)


def unguarded_main() -> str | None:
    """The one-line message when worker processes started now would run the calling script
    again: the main module is a file (``python script.py``, ``python -m pkg.script``) that
    ``spawn`` (what :func:`process_pool` uses) imports in every worker, and the statement of its
    top level that is running now is not under ``if __name__ == "__main__":``; ``None``
    otherwise (an interactive session, ``python -c``, a notebook, a guarded script, a worker
    itself).

    The statement is found from the frame of the main module's top level on the call stack
    and the module's source (:mod:`ast`)."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if main is None or path is None or getattr(main, "__name__", None) != "__main__":
        return None
    spec_name = getattr(getattr(main, "__spec__", None), "name", None) or ""
    if spec_name == "__main__" or spec_name.endswith(".__main__") or \
            os.path.splitext(os.path.basename(path))[0] == "ipython":
        return None  # what spawn does not import again (multiprocessing.spawn)
    frame = inspect.currentframe()
    while frame is not None and not (frame.f_globals is vars(main) and frame.f_code.co_name == "<module>"):
        frame = frame.f_back
    if frame is None:
        return None
    line = frame.f_lineno
    try:
        with open(path, "rb") as fh:
            tree = ast.parse(fh.read())
    except (OSError, SyntaxError, ValueError):
        return None
    for node in tree.body:
        end = getattr(node, "end_lineno", None) or node.lineno
        if node.lineno <= line <= end:
            if _is_main_guard(node):
                return None
            break
    name = os.path.basename(path)
    return (f"{name}, line {line}: worker processes (spawn) import {name} again and would run this "
            f"line again; put the sweep under 'if __name__ == \"__main__\":' in {name}")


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
    if isinstance(executor, InlineExecutor):
        return 1
    workers = getattr(executor, "max_workers", None)  # WorkerPool's, or an executor's that says it
    if isinstance(workers, int) and workers > 0:
        return 2 * workers
    return 2 * (os.cpu_count() or 1)


def shut_down(executor, *, interrupted: bool) -> None:
    """Shut down an executor this module made; after Ctrl-C without waiting for running points.

    The workers of our own pool are then killed.  One killed while it was writing its result
    leaves part of a message in the pool's result pipe, and the pool's manager thread (CPython's
    ``concurrent.futures.process``) waits for the rest of it for ever; the interpreter joins that
    thread at exit, so the process would never end.  Such a thread, still alive a moment after
    the kill, is recorded (:func:`pool_left_stuck`), so that the command line can end the
    process without joining it (:func:`ngcrack.cli.main.console`)."""
    if not interrupted:
        executor.shutdown(wait=True)
        return
    own = isinstance(executor, WorkerPool)
    manager = getattr(executor, "_executor_manager_thread", None) if own else None  # shutdown drops it
    executor.shutdown(wait=False, cancel_futures=True)
    processes = executor.processes() if own else []
    for proc in processes:  # our own pool: its running points are abandoned
        with contextlib.suppress(Exception):
            proc.kill()  # the workers ignore SIGTERM (_init_worker)
    for proc in processes:
        with contextlib.suppress(Exception):
            proc.join(5)
    if isinstance(manager, threading.Thread):
        manager.join(2.0)
        if manager.is_alive():
            _STUCK.append(manager)


def pool_left_stuck() -> bool:
    """Whether :func:`shut_down` left a pool's manager thread waiting on a killed worker's result
    (the interpreter's exit would then wait for it for ever)."""
    return any(thread.is_alive() for thread in _STUCK)
