// SPDX-License-Identifier: LGPL-2.1-or-later
// Builds and parses the "colorhisttrack-command" upstream event (see chtcommand.h).

#include "chtcommand.h"

#include <cmath>
#include <cstring>

namespace
{

constexpr const char *kActionNames[] = {"add", "remove", "clear"};

gboolean fail(gchar **error, gchar *message)
{
    if (error)
        *error = message;
    else
        g_free(message);
    return FALSE;
}

// Reads a double field that must be present and finite.
bool readNumber(const GstStructure *s, const char *field, gdouble &value, gchar **error)
{
    if (!gst_structure_has_field(s, field)) {
        fail(error, g_strdup_printf("add: field \"%s\" is missing", field));
        return false;
    }
    if (!gst_structure_get_double(s, field, &value)) {
        fail(error,
            g_strdup_printf("add: field \"%s\" must be a double, not %s", field,
                g_type_name(gst_structure_get_field_type(s, field))));
        return false;
    }
    if (!std::isfinite(value)) {
        fail(error, g_strdup_printf("add: field \"%s\" is not a finite number", field));
        return false;
    }
    return true;
}

} // namespace

GstEvent *gst_cht_command_event_new_add(
    gdouble x, gdouble y, gdouble width, gdouble height, gboolean normalized, const gchar *label)
{
    GstStructure *s = gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action", G_TYPE_STRING, "add",
        "x", G_TYPE_DOUBLE, x, "y", G_TYPE_DOUBLE, y, "width", G_TYPE_DOUBLE, width, "height",
        G_TYPE_DOUBLE, height, "normalized", G_TYPE_BOOLEAN, normalized, nullptr);
    if (label)
        gst_structure_set(s, "label", G_TYPE_STRING, label, nullptr);
    return gst_event_new_custom(GST_EVENT_CUSTOM_UPSTREAM, s);
}

GstEvent *gst_cht_command_event_new_add_request(gdouble x, gdouble y, gdouble width, gdouble height,
    gboolean normalized, const gchar *label, guint request_id)
{
    GstEvent *event = gst_cht_command_event_new_add(x, y, width, height, normalized, label);
    gst_structure_set(
        gst_event_writable_structure(event), "request-id", G_TYPE_UINT, request_id, nullptr);
    return event;
}

GstEvent *gst_cht_command_event_new_remove(guint id)
{
    return gst_event_new_custom(GST_EVENT_CUSTOM_UPSTREAM,
        gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action", G_TYPE_STRING, "remove", "id",
            G_TYPE_UINT, id, nullptr));
}

GstEvent *gst_cht_command_event_new_clear(void)
{
    return gst_event_new_custom(GST_EVENT_CUSTOM_UPSTREAM,
        gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action", G_TYPE_STRING, "clear", nullptr));
}

gboolean gst_cht_command_event_is(GstEvent *event)
{
    g_return_val_if_fail(GST_IS_EVENT(event), FALSE);
    return GST_EVENT_TYPE(event) == GST_EVENT_CUSTOM_UPSTREAM
        && gst_event_has_name(event, GST_CHT_COMMAND_EVENT_NAME);
}

gboolean gst_cht_command_event_parse(GstEvent *event, GstChtCommand *command, gchar **error)
{
    g_return_val_if_fail(GST_IS_EVENT(event), FALSE);
    g_return_val_if_fail(command != nullptr, FALSE);
    if (!gst_cht_command_event_is(event))
        return fail(error,
            g_strdup_printf(
                "not a custom upstream event named \"%s\"", GST_CHT_COMMAND_EVENT_NAME));
    const GstStructure *s = gst_event_get_structure(event);
    const gchar *action = gst_structure_get_string(s, "action");
    if (!action)
        return fail(error, g_strdup("field \"action\" (a string) is missing"));

    GstChtCommand c{};
    bool known = false;
    for (int i = 0; i < 3; ++i)
        if (std::strcmp(action, kActionNames[i]) == 0) {
            c.action = static_cast<GstChtCommandAction>(i);
            known = true;
        }
    if (!known)
        return fail(error, g_strdup_printf("unknown action \"%s\" (add, remove or clear)", action));

    if (c.action == GST_CHT_COMMAND_ADD) {
        if (!readNumber(s, "x", c.x, error) || !readNumber(s, "y", c.y, error)
            || !readNumber(s, "width", c.width, error) || !readNumber(s, "height", c.height, error))
            return FALSE;
        if (!gst_structure_get_boolean(s, "normalized", &c.normalized))
            return fail(error, g_strdup("add: field \"normalized\" (a boolean) is missing"));
        if (c.width <= 0 || c.height <= 0)
            return fail(
                error, g_strdup_printf("add: the size %gx%g is not positive", c.width, c.height));
        if (c.normalized
            && (c.x < 0 || c.y < 0 || c.x + c.width > 1.0 + 1e-9 || c.y + c.height > 1.0 + 1e-9))
            return fail(error,
                g_strdup_printf("add: the normalised box %g,%g %gx%g is not inside 0..1", c.x, c.y,
                    c.width, c.height));
        if (gst_structure_has_field(s, "request-id")
            && !gst_structure_get_uint(s, "request-id", &c.request_id))
            return fail(error, g_strdup("add: field \"request-id\" must be a uint"));
        if (gst_structure_has_field(s, "label")) {
            c.label = gst_structure_get_string(s, "label");
            if (!c.label)
                return fail(error, g_strdup("add: field \"label\" must be a string"));
        }
    } else if (c.action == GST_CHT_COMMAND_REMOVE) {
        if (!gst_structure_get_uint(s, "id", &c.id))
            return fail(error, g_strdup("remove: field \"id\" (a uint) is missing"));
        if (c.id == 0)
            return fail(error, g_strdup("remove: id 0 names no target (ids start at 1)"));
    }
    *command = c;
    return TRUE;
}

namespace
{
constexpr const char *kOutcomeNames[] = {"started", "refused", "failed"};
}

GstEvent *gst_cht_command_result_event_new(
    guint request_id, GstChtCommandOutcome outcome, guint id, const gchar *message)
{
    GstStructure *s = gst_structure_new(GST_CHT_COMMAND_RESULT_EVENT_NAME, "request-id",
        G_TYPE_UINT, request_id, "outcome", G_TYPE_STRING, kOutcomeNames[outcome], "id",
        G_TYPE_UINT, id, nullptr);
    if (message)
        gst_structure_set(s, "message", G_TYPE_STRING, message, nullptr);
    return gst_event_new_custom(GST_EVENT_CUSTOM_DOWNSTREAM, s);
}

gboolean gst_cht_command_result_event_parse(GstEvent *event, GstChtCommandResult *result)
{
    g_return_val_if_fail(GST_IS_EVENT(event), FALSE);
    g_return_val_if_fail(result != nullptr, FALSE);
    if (GST_EVENT_TYPE(event) != GST_EVENT_CUSTOM_DOWNSTREAM
        || !gst_event_has_name(event, GST_CHT_COMMAND_RESULT_EVENT_NAME))
        return FALSE;
    const GstStructure *s = gst_event_get_structure(event);
    GstChtCommandResult r{};
    const gchar *outcome = gst_structure_get_string(s, "outcome");
    if (!gst_structure_get_uint(s, "request-id", &r.request_id) || r.request_id == 0 || !outcome
        || !gst_structure_get_uint(s, "id", &r.id))
        return FALSE;
    bool known = false;
    for (int i = 0; i < 3; ++i)
        if (std::strcmp(outcome, kOutcomeNames[i]) == 0) {
            r.outcome = static_cast<GstChtCommandOutcome>(i);
            known = true;
        }
    if (!known || (r.outcome == GST_CHT_COMMAND_STARTED) != (r.id != 0))
        return FALSE;
    r.message = gst_structure_get_string(s, "message");
    *result = r;
    return TRUE;
}
