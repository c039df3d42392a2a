/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The "colorhisttrack-command" upstream event: start, stop and clear targets from downstream. */
#pragma once

#include <gst/gst.h>

G_BEGIN_DECLS

/**
 * GstChtCommandAction:
 * What a colorhisttrack-command event asks of the `colorhisttrack` upstream of it.
 */
typedef enum {
    GST_CHT_COMMAND_ADD = 0,
    GST_CHT_COMMAND_REMOVE = 1,
    GST_CHT_COMMAND_CLEAR = 2,
} GstChtCommandAction;

/* The name of the event's structure. */
#define GST_CHT_COMMAND_EVENT_NAME "colorhisttrack-command"

/**
 * GstChtCommand:
 * @action: add, remove or clear
 * @x, @y, @width, @height: the box of an add, in pixels or (@normalized) fractions 0..1 of the
 *   frame's width and height
 * @normalized: whether the box is in fractions of the frame
 * @label: who sent it, or NULL: colorhisttrack names the command by it in its log and warnings
 *   (mavlinkcamera's adds say "mavlink"); points into the event, valid while it lives
 * @id: the target a remove takes out
 * @request_id: an add's request id (0 = none): colorhisttrack echoes it in a
 *   colorhisttrack-command-result event downstream once the add is applied
 *
 * A parsed colorhisttrack-command event.
 */
typedef struct {
    GstChtCommandAction action;
    gdouble x, y, width, height;
    gboolean normalized;
    const gchar *label;
    guint id;
    guint request_id;
} GstChtCommand;

/* The name of the result event's structure. */
#define GST_CHT_COMMAND_RESULT_EVENT_NAME "colorhisttrack-command-result"

/**
 * GstChtCommandOutcome:
 * What became of an add that carried a request id.
 */
typedef enum {
    GST_CHT_COMMAND_STARTED = 0, /* the target runs under the result's id */
    GST_CHT_COMMAND_REFUSED = 1, /* the box cannot be tracked (empty or outside the frame) */
    GST_CHT_COMMAND_FAILED = 2, /* anything else */
} GstChtCommandOutcome;

/**
 * GstChtCommandResult:
 * @request_id: the add's request id
 * @outcome: started, refused or failed
 * @id: the new target's id when started, else 0
 * @message: why it was not started, or NULL; points into the event
 *
 * A parsed colorhisttrack-command-result event: the answer to an add with a request id, sent
 * downstream (serialized, before the frame the target first appears on) by colorhisttrack.
 */
typedef struct {
    guint request_id;
    GstChtCommandOutcome outcome;
    guint id;
    const gchar *message;
} GstChtCommandResult;

/* A new GST_EVENT_CUSTOM_UPSTREAM event that adds a target with box @x,@y,@width,@height
 * (fractions of the frame when @normalized, else pixels); @label may be NULL. */
GstEvent *gst_cht_command_event_new_add(
    gdouble x, gdouble y, gdouble width, gdouble height, gboolean normalized, const gchar *label);

/* As gst_cht_command_event_new_add(), with a @request_id (not 0) that colorhisttrack echoes
 * back in a colorhisttrack-command-result event, so that the sender knows its own target. */
GstEvent *gst_cht_command_event_new_add_request(gdouble x, gdouble y, gdouble width, gdouble height,
    gboolean normalized, const gchar *label, guint request_id);

/* A new event that removes target @id. */
GstEvent *gst_cht_command_event_new_remove(guint id);

/* A new event that removes every target. */
GstEvent *gst_cht_command_event_new_clear(void);

/* Whether @event is a colorhisttrack-command event (valid or not). */
gboolean gst_cht_command_event_is(GstEvent *event);

/* Parses @event into @command. On failure returns FALSE and, when @error is not NULL, sets it
 * to a newly allocated message naming what is wrong (free with g_free). */
gboolean gst_cht_command_event_parse(GstEvent *event, GstChtCommand *command, gchar **error);

/* A new GST_EVENT_CUSTOM_DOWNSTREAM (serialized) result event; @message may be NULL. */
GstEvent *gst_cht_command_result_event_new(
    guint request_id, GstChtCommandOutcome outcome, guint id, const gchar *message);

/* Parses a result event; FALSE when @event is not a valid one. */
gboolean gst_cht_command_result_event_parse(GstEvent *event, GstChtCommandResult *result);

G_END_DECLS
