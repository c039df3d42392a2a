# SPDX-License-Identifier: LGPL-2.1-or-later
# The installed meta library's sources: the fingerprint and tracking metas (introspected as
# GstCht-1.0) and the colorhisttrack-command event (not introspected). The library, its .pc and
# its typelib are built by gst/meson.build, so that they land in build/gst beside the plugins.
chtmeta_sources = files('gstchtfingerprintmeta.cpp', 'gstchttrackmeta.cpp')
chtmeta_headers = files('gstchtfingerprintmeta.h', 'gstchttrackmeta.h')
chtmeta_command_sources = files('chtcommand.cpp')
chtmeta_command_headers = files('chtcommand.h')
chtmeta_inc = include_directories('.')
