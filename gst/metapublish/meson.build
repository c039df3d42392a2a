# SPDX-License-Identifier: LGPL-2.1-or-later
# chtmetapublish: each frame's targets as one JSON line to a file, stdout or UDP.
metapublish_sources = files('gstchtmetapublish.cpp')
metapublish_inc = include_directories('.')
