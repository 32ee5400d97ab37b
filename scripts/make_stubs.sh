#!/usr/bin/env bash
# Regenerates python/monaca/_core.pyi, the type stubs of the private extension module, from
# the built module (pybind11-stubgen). tests/python/test_stubs.py checks they are current.
# The array shapes and dict types come from the bindings' own signatures (bindings/stub_types.hpp:
# numpy.ndarray[tuple[int, Literal[3]], dtype[float64]] for results, ArrayLike with the shape in
# words for arguments), so the file needs no editing by hand.
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/python -m pip install -q --disable-pip-version-check pybind11-stubgen
tmp=$(mktemp -d)
.venv/bin/pybind11-stubgen monaca._core -o "$tmp" --numpy-array-wrap-with-annotated
cp "$tmp/monaca/_core.pyi" python/monaca/_core.pyi
rm -rf "$tmp"
