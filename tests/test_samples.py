"""The sample CMU clips: the registry agrees with the clip folder, and fetching uses the cache.

Fetching is tested against an HTTP server on 127.0.0.1 laid out like GitHub's raw files
(``/{repository}/{commit}/{path}``), serving a small registry of files the test writes.
"""
from __future__ import annotations

import functools
import hashlib
import http.server
import threading

import pytest

from conftest import converted_files
from walkfit.cli import main
from walkfit.errors import DownloadError, InputError
from walkfit.mocap import _samples as samples
from walkfit.mocap._cmu import INDEX_FILENAME


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def readme_rows(readme: str) -> dict[str, list[str]]:
    """The README's table of files: file name -> its cells."""
    rows = {}
    for line in readme.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| `") and len(cells) == 10:
            rows[cells[0].strip("`")] = cells
    return rows


def test_registry_matches_the_readme_beside_the_clips(shared_cmu_dir):
    rows = readme_rows((shared_cmu_dir.parent / "README.md").read_text(encoding="utf-8"))
    assert set(rows) - {INDEX_FILENAME} == {f.name for f in samples.SAMPLE_FILES}
    for file in samples.SAMPLE_FILES:
        row = rows[file.name]
        source = row[8]                       # `owner/repo` @ `commit12` : `path` (renamed)
        repository, commit, path = source.split("`")[1], source.split("`")[3], source.split("`")[5]
        assert (repository, path.removesuffix(" (renamed)")) == (file.repository, file.path), file
        assert samples.COMMITS[file.repository].startswith(commit), file
        assert samples.COMMITS[file.repository] in (shared_cmu_dir.parent / "README.md").read_text()
        assert (int(row[6]), row[9].strip("`")) == (file.size, file.sha256), file


def test_clip_folder_holds_the_registry_files_byte_for_byte(cmu_dir):
    """A folder of real clips holds every sample file; the offline folder the shipped ones."""
    for file in samples.SHIPPED_CLIPS if converted_files() else samples.SAMPLE_FILES:
        data = (cmu_dir / file.name).read_bytes()
        assert (len(data), sha256(data)) == (file.size, file.sha256), file.name


def test_shipped_clips_are_the_registry_files_byte_for_byte_with_their_credits():
    folder = samples.shipped_clip_folder()
    assert sorted(p.name for p in folder.glob("*.bvh")) == [f.name for f in samples.SHIPPED_CLIPS]
    for file in samples.SHIPPED_CLIPS:
        data = (folder / file.name).read_bytes()
        assert (len(data), sha256(data)) == (file.size, file.sha256), file.name
    credits = (folder / "README.md").read_text(encoding="utf-8")
    assert "mocap.cs.cmu.edu" in credits and "NSF EIA-0196217" in credits
    assert samples.COMMITS[samples.SHIPPED_CLIPS[0].repository] in credits
    assert sum(f.size for f in samples.SHIPPED_CLIPS) < 1.1e6


def test_the_default_clip_is_shipped():
    assert f"{samples.DEFAULT_CLIP}.bvh" in {f.name for f in samples.SHIPPED_CLIPS}


class Mirror:
    """A raw-file server for a registry of two small files written by the test."""

    def __init__(self, root, monkeypatch):
        self.files = {"07_01.bvh": b"HIERARCHY\nROOT Hips\n" * 500, "07.asf": b":version 1.10\n" * 40}
        self.registry = tuple(samples.SampleFile(name, "someone/clips", f"data/{name}", len(data),
                                                 sha256(data)) for name, data in self.files.items())
        monkeypatch.setattr(samples, "SAMPLE_FILES", self.registry)
        monkeypatch.setitem(samples.COMMITS, "someone/clips", "0" * 40)
        for file in self.registry:
            self.write(root, file.name, self.files[file.name])
        self.requests = []
        mirror = self

        class Handler(http.server.SimpleHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def do_GET(self):
                mirror.requests.append(self.path)
                super().do_GET()

        self.httpd = http.server.ThreadingHTTPServer(
            ("127.0.0.1", 0), functools.partial(Handler, directory=str(root)))
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}"
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    @staticmethod
    def write(root, name, data):
        path = root / "someone" / "clips" / ("0" * 40) / "data" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def mirror(tmp_path, monkeypatch):
    server = Mirror(tmp_path / "site", monkeypatch)
    yield server
    server.close()


def test_samples_are_fetched_once_then_found_in_the_cache(mirror, tmp_path):
    cache = tmp_path / "cache"
    assert samples.cached_samples(cache) is None
    calls = []
    folder = samples.fetch_samples(cache_dir=cache, base_url=mirror.url,
                                   progress=lambda done, total: calls.append((done, total)))
    assert folder == cache / "samples" == samples.cached_samples(cache)
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == mirror.files
    assert len(mirror.requests) == 2
    total = sum(len(data) for data in mirror.files.values())
    assert calls[-1] == (total, total) and all(t == total for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    # the second call asks the server for nothing
    samples.fetch_samples(cache_dir=cache, base_url=mirror.url)
    assert len(mirror.requests) == 2


def test_a_damaged_cached_sample_is_fetched_again(mirror, tmp_path):
    cache = tmp_path / "cache"
    samples.fetch_samples(cache_dir=cache, base_url=mirror.url)
    (cache / "samples" / "07.asf").write_bytes(b"damaged\n")
    samples.fetch_samples(cache_dir=cache, base_url=mirror.url)
    assert (cache / "samples" / "07.asf").read_bytes() == mirror.files["07.asf"]
    assert mirror.requests.count("/someone/clips/" + "0" * 40 + "/data/07.asf") == 2


def test_a_sample_with_the_wrong_bytes_is_refused(mirror, tmp_path):
    Mirror.write(tmp_path / "site", "07.asf", b":version 1.10\nedited\n")
    with pytest.raises(DownloadError, match="checksum mismatch") as info:
        samples.fetch_samples(cache_dir=tmp_path / "cache", base_url=mirror.url, retries=0)
    assert mirror.url + "/someone/clips/" in str(info.value) and "07.asf" in str(info.value)
    assert not (tmp_path / "cache" / "samples" / "07.asf").exists()
    assert (tmp_path / "cache" / "samples" / "07_01.bvh").is_file()     # fetched before it: kept


def test_the_mirror_comes_from_the_environment(mirror, tmp_path, monkeypatch):
    monkeypatch.setenv("WALKFIT_SAMPLES_URL", mirror.url)
    folder = samples.fetch_samples(["07.asf"], cache_dir=tmp_path / "cache")
    assert [p.name for p in folder.iterdir()] == ["07.asf"]
    assert samples.sample_url(mirror.registry[0]).startswith(mirror.url + "/someone/clips/")


def test_samples_command_prints_the_folder(mirror, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("WALKFIT_SAMPLES_URL", mirror.url)
    assert main(["samples", "--cache-dir", str(tmp_path / "cache")]) == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / "cache" / "samples")
    assert main(["samples", "--list"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert [line.split("\t")[0] for line in listed] == list(mirror.files)


def _samples_command(tmp_path, url):
    import os
    import subprocess
    import sys

    env = {**os.environ, "WALKFIT_SAMPLES_URL": url}
    return subprocess.run([sys.executable, "-m", "walkfit", "samples", "--quiet", "--cache-dir",
                           str(tmp_path / "cache")], env=env, capture_output=True, text=True,
                          timeout=120)


def test_samples_quiet_prints_only_the_folder(mirror, tmp_path, monkeypatch, capfd):
    """At the file descriptors, so that pooch's own log handler would be seen too."""
    monkeypatch.setenv("WALKFIT_SAMPLES_URL", mirror.url)
    assert main(["samples", "--quiet", "--cache-dir", str(tmp_path / "cache")]) == 0
    out, err = capfd.readouterr()
    assert (out, err) == (f"{tmp_path / 'cache' / 'samples'}\n", "")
    assert len(mirror.requests) == len(mirror.files)


def test_samples_offline_prints_nothing_on_stdout_and_fails(tmp_path):
    done = _samples_command(tmp_path, "http://127.0.0.1:9")      # nothing listens on port 9
    assert done.returncode != 0 and done.stdout == ""
    assert "walkfit: error:" in done.stderr and "Traceback" not in done.stderr


def test_unknown_sample_names_and_bad_urls_are_refused(tmp_path):
    with pytest.raises(InputError, match="no such sample file"):
        samples.fetch_samples(["07_01.bvh", "99_99.bvh"], cache_dir=tmp_path)
    with pytest.raises(InputError, match="base_url"):
        samples.fetch_samples(cache_dir=tmp_path, base_url="file:///clips")
    assert not (tmp_path / "samples").exists()
