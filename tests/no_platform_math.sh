#!/usr/bin/env bash
# No platform libm function reaches the state: the engine's sources call
# transcendental functions only through revsph::math (math.hpp, backed by
# portable_math.hpp). Allowed elsewhere: the picture's axis labels
# (src/io/picture.cpp) and the buffers' bit-cost report (information_buffer.hpp).
# Control: the pattern finds a call planted in a copy of a source file.
set -u
source_dir=$1
pattern='std::(pow|exp|exp2|expm1|log|log2|log10|log1p|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|cbrt|hypot|erf|erfc|tgamma|lgamma)\('
found=$(grep -rnE "$pattern" "$source_dir/src" "$source_dir/include" \
        | grep -v -e "include/revsph/portable_math.hpp:" -e "src/io/picture.cpp:" -e "include/revsph/information_buffer.hpp:" || true)
failures=0
if [ -n "$found" ]; then
  echo "FAIL platform libm calls in the engine's sources:"
  echo "$found"
  failures=1
else
  echo "ok   no platform libm call in the engine's sources"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/math::exponential(/std::exp(/' "$source_dir/include/revsph/terms/background_pressure.hpp" > "$work/planted.hpp"
if grep -qE "$pattern" "$work/planted.hpp"; then echo "ok   control: a planted std::exp is found"; else echo "FAIL control"; failures=1; fi
[ "$failures" -eq 0 ]
