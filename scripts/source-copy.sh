# SPDX-License-Identifier: LGPL-2.1-or-later
# Sourced by deb.sh and arm64.sh: copies the tracked and untracked-but-not-ignored files (no
# build dirs, no out/) into a scratch folder named as Debian wants the source tree, sets
# $version, $work (removed at exit) and $src.
version=$(dpkg-parsechangelog -l debian/changelog -S Version)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src="$work/colorhisttrack-$version"
mkdir -p "$src"
git ls-files -z --cached --others --exclude-standard | while IFS= read -r -d '' f; do
  [ -e "$f" ] && printf '%s\0' "$f"
done | xargs -0 cp --parents -t "$src"
