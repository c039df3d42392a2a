# SPDX-License-Identifier: LGPL-2.1-or-later
# tileservo: the tracked target's image tile as one byte per frame on a serial line.
tileservo_sources = files('gsttileservo.cpp')
tileservo_inc = include_directories('.')
