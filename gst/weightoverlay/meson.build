# SPDX-License-Identifier: LGPL-2.1-or-later
# weightoverlay and its plugin module chtoverlay (the only one that draws with OpenCV).
weightoverlay_sources = files('gstweightoverlay.cpp', 'overlayplugin.cpp')
weightoverlay_inc = include_directories('.')
