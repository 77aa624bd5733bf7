import os

# The suite runs the laws uncompiled (the reference: the bytes of tests/data/law-oracle.npz)
# unless FFSM_JIT=1 is set; test_compiled_law.py runs the compiled law in subprocesses.
os.environ.setdefault("FFSM_JIT", "0")

import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(20231001)


#: Dask's background work turned down for the suite's cluster, which idles between its tests
#: until the session ends: no statistical profiler (a sample every 10 ms), the event-loop tick
#: and system monitor every few seconds. Idle, two workers then cost ~0.04 CPU-s per second
#: instead of ~0.13 (measured); the cases run as they would anyway.
QUIET_DASK = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.tick.limit": "30s",
}


@pytest.fixture(scope="session")
def dask_client():
    """One LocalCluster of two single-threaded worker processes for every engine test
    (a cluster start-up costs seconds on two cores)."""
    import dask
    from distributed import Client, LocalCluster

    with dask.config.set(QUIET_DASK):
        cluster = LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=50,
            env={"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"},
        )
        c = Client(cluster)
        yield c
        c.close()
        cluster.close()
