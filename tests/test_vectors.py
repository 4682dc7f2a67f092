"""Word-vector loaders (Numberbatch text, mini.h5, GloVe), concept vectors and the distance cache."""

from __future__ import annotations

import gzip
import sys

import numpy as np
import pandas as pd
import pytest

from harness.knowledge import distances
from harness.knowledge.vectors import (GLOVE_LABEL, VectorSourceError, check_word2vec_header, cosine_distances,
                                       frame_vectors, load_mini_h5, load_numberbatch_text)
from synthetic_vectors import write_word2vec


def small_file(tmp_path, rows, header=None, name="nb.txt.gz"):
    path = tmp_path / name
    dim = len(next(iter(rows.values())))
    with gzip.open(path, "wt", encoding="utf-8") as fh:
        fh.write(header if header is not None else f"{len(rows)} {dim}\n")
        for k, v in rows.items():
            fh.write(k + " " + " ".join(map(str, v)) + "\n")
    return path


def test_numberbatch_text_phrases_words_digits_and_missing(tmp_path):
    path = small_file(tmp_path, {"fishing_rod": [1, 0, 0], "fishing": [0, 1, 0], "rod": [0, 0, 1],
                                 "glass": [1, 1, 0], "pane": [0, 1, 1], "music_disc_##": [3, 0, 0],
                                 "void": [0, 0, 0]})
    nb = load_numberbatch_text(path)
    assert nb.label == "word2vec:nb.txt.gz" and nb.dim == 3 and len(nb.checksum) == 64
    published = tmp_path / "numberbatch-en-19.08.txt.gz"
    published.write_bytes(path.read_bytes())
    assert load_numberbatch_text(published).label == "numberbatch-en-19.08"
    np.testing.assert_array_equal(nb.concept_vector("/c/en/fishing_rod"), [1, 0, 0])   # phrase vector
    np.testing.assert_array_equal(nb.concept_vector("/c/en/glass_pane"), [0.5, 1, 0.5])  # mean of words
    np.testing.assert_array_equal(nb.concept_vector("/c/en/music_disc_13"), [3, 0, 0])  # digits -> #
    assert nb.concept_vector("/c/en/glass_door") is None       # a word is missing: no vector at all
    assert nb.concept_vector("/c/en/void") is None             # a zero vector is no vector
    matrix, missing = nb.concept_matrix(["/c/en/glass", "/c/en/minecart"])
    assert missing == ("/c/en/minecart",) and np.isnan(matrix[1]).all() and not np.isnan(matrix[0]).any()


def test_numberbatch_text_keeps_only_wanted_terms_and_english(tmp_path):
    path = small_file(tmp_path, {"/c/en/boat": [1, 0], "/c/fr/bateau": [1, 0], "/c/en/lake": [0, 1]})
    nb = load_numberbatch_text(path, wanted={"boat"})
    assert set(nb.keys) == {"boat"} and nb.vocabulary == {"boat", "lake"}
    assert nb.known_uris() == {"/c/en/boat", "/c/en/lake"}


@pytest.mark.parametrize("header, rows, message", [
    ("boat 1 0\n", {"lake": [0, 1]}, "not a word2vec 'count dim' header"),
    ("2 3\n", {"lake": [0, 1]}, "2 values, the header says 3"),
])
def test_numberbatch_text_format_errors(tmp_path, header, rows, message):
    with pytest.raises(VectorSourceError, match=message):
        load_numberbatch_text(small_file(tmp_path, rows, header))


def test_numberbatch_text_truncated_gzip_and_missing_file(tmp_path):
    path = small_file(tmp_path, {f"w{i}": [i, 1] for i in range(2000)})
    cut = tmp_path / "cut.txt.gz"
    cut.write_bytes(path.read_bytes()[:-200])
    with pytest.raises(VectorSourceError, match="not a readable word2vec"):
        load_numberbatch_text(cut)
    with pytest.raises(VectorSourceError, match="no such vector file"):
        load_numberbatch_text(tmp_path / "absent.txt.gz")
    assert check_word2vec_header(path) == (2000, 2)


def test_mini_h5_frame_is_english_int8_over_64():
    frame = pd.DataFrame(np.array([[64, -64], [127, 0], [32, 32]], dtype=np.int8),
                         index=["/c/en/boat", "/c/fr/bateau", "/c/en/lake"])
    mini = frame_vectors(frame, "mini.h5 (test)", "0" * 64)
    assert mini.matrix.dtype.kind == "f"
    np.testing.assert_array_equal(mini.concept_vector("/c/en/boat"), [1.0, -1.0])
    np.testing.assert_array_equal(mini.concept_vector("/c/en/lake"), [0.5, 0.5])
    assert mini.concept_vector("/c/en/bateau") is None


def test_mini_h5_without_tables_says_how_to_install(tmp_path, monkeypatch):
    path = tmp_path / "mini.h5"
    path.write_bytes(b"\x89HDF\r\n\x1a\n")
    monkeypatch.setitem(sys.modules, "tables", None)   # as if the optional package were not installed
    with pytest.raises(VectorSourceError, match=r"needs the optional package 'tables' .*pip install"):
        load_mini_h5(path)


def test_cosine_distances_nan_for_missing_rows():
    d = cosine_distances(np.array([[1.0, 0.0], [0.0, 2.0], [np.nan, np.nan], [-3.0, 0.0]]))
    assert d[0, 1] == pytest.approx(1.0) and d[0, 3] == pytest.approx(2.0) and d[0, 0] == 0.0
    assert np.isnan(d[2]).all() and np.isnan(d[:, 2]).all()
    np.testing.assert_allclose(d, d.T)


def test_glove_stand_in(glove):
    assert glove.label == GLOVE_LABEL == "glove-6B-50d (stand-in)"
    assert glove.dim == 50 and len(glove.keys) >= 399_000
    np.testing.assert_allclose(glove.concept_vector("/c/en/glass_pane"),
                               (glove.term_vector("glass") + glove.term_vector("pane")) / 2)
    assert glove.concept_vector("/c/en/minecart") is None and glove.concept_vector("/c/en/spawner") is None
    assert glove.key("music_disc_13") == "music_disc_13"   # GloVe keeps digits


def test_distances_are_cached_by_checksum_and_concepts(tmp_path):
    vectors = {"boat": np.array([1.0, 0.0]), "lake": np.array([1.0, 1.0])}
    source = load_numberbatch_text(write_word2vec(tmp_path / "v.txt.gz", vectors))
    loads = []

    def load():
        loads.append(1)
        return source

    concepts = ["/c/en/boat", "/c/en/lake", "/c/en/minecart"]
    first = distances.cached(tmp_path / "cache", source.checksum, source.label, concepts, load)
    second = distances.cached(tmp_path / "cache", source.checksum, source.label, concepts, load)
    assert len(loads) == 1
    np.testing.assert_array_equal(first.distances, second.distances)
    assert second.missing == ("/c/en/minecart",) and second.distances[0, 1] == pytest.approx(1 - 2 ** -0.5)
    distances.cached(tmp_path / "cache", "another checksum", source.label, concepts, load)
    distances.cached(tmp_path / "cache", source.checksum, source.label, concepts[:2], load)
    assert len(loads) == 3
    assert not list((tmp_path / "cache").glob("*.tmp"))
