"""The numba cache of the film kernel follows its sources (dynamics.film.compiled_cache)."""

from dynamics.film import compiled_cache

MODULES = ("bingham", "quadrature", "kernel")


def _tree(tmp_path):
    for name in MODULES:
        (tmp_path / f"{name}.py").write_text(f"# {name}\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    return cache


def _cached(cache, names=MODULES):
    files = []
    for name in names:
        for suffix in ("nbi", "nbc"):
            path = cache / f"{name}.f-10.py311.{suffix}"
            path.write_bytes(b"machine code")
            files.append(path)
    return files


def test_an_unchanged_source_keeps_the_cache(tmp_path):
    cache = _tree(tmp_path)
    compiled_cache.refresh(tmp_path, MODULES)          # stamps the sources
    files = _cached(cache)
    assert compiled_cache.refresh(tmp_path, MODULES) == 0
    assert all(path.exists() for path in files)


def test_a_changed_dependency_clears_every_compiled_module(tmp_path):
    # numba alone would keep kernel.*'s code: only quadrature.py changed
    cache = _tree(tmp_path)
    compiled_cache.refresh(tmp_path, MODULES)
    files = _cached(cache)
    other = cache / "unrelated.f-1.py311.nbi"
    other.write_bytes(b"kept")
    (tmp_path / "quadrature.py").write_text("# quadrature, edited\n")
    assert compiled_cache.refresh(tmp_path, MODULES) == len(files)
    assert not any(path.exists() for path in files) and other.exists()
    assert compiled_cache.refresh(tmp_path, MODULES) == 0   # stamped again


def test_a_cache_without_a_stamp_is_not_trusted(tmp_path):
    cache = _tree(tmp_path)
    files = _cached(cache, ("kernel",))
    assert compiled_cache.refresh(tmp_path, MODULES) == len(files)


def test_a_cold_cache_is_announced_once_and_a_warm_one_never(tmp_path, monkeypatch, caplog):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(compiled_cache, "_announced", False)
    cache = _tree(tmp_path)
    caplog.set_level("INFO", logger="dynamics")
    assert compiled_cache.announce_compile(tmp_path)            # nothing cached: compiles
    assert not compiled_cache.announce_compile(tmp_path)        # once per process
    assert [r.message for r in caplog.records] == [compiled_cache.COMPILE_NOTICE]
    monkeypatch.setattr(compiled_cache, "_announced", False)
    _cached(cache, ("kernel",))
    assert not compiled_cache.announce_compile(tmp_path)        # machine code there: loads


def test_the_notice_comes_with_a_kernel_call_not_with_building_a_damper(monkeypatch, caplog):
    """A refused command builds dampers while it validates, then stops: it must print its one
    line only, so a cold cache is announced when a run-up or a vectorised force needs the
    kernel, not when a damper is built (CI's fresh checkout printed it on refusals)."""
    from dynamics.example import damper_example

    monkeypatch.setattr(compiled_cache, "_announced", False)
    monkeypatch.setattr(compiled_cache, "is_cold", lambda folder=None: True)
    caplog.set_level("INFO", logger="dynamics")
    damper = damper_example()
    assert [r.message for r in caplog.records] == []
    assert damper.compiled_support() is not None
    assert [r.message for r in caplog.records] == [compiled_cache.COMPILE_NOTICE]
