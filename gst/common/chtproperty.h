// SPDX-License-Identifier: LGPL-2.1-or-later
// One way to declare an element's properties: a table of rows over the element's Settings,
// from which the GObject properties are installed, set and read. A row names the property,
// builds its GParamSpec (range and default, the default read from Settings{}), writes a GValue
// into a Settings (or refuses it, saying why) and reads one out. Read-only counter rows read
// from the element itself. Every element of the project declares its properties this way.
#pragma once

#include <gst/gst.h>

#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "chtmutex.h"

namespace chtgst
{

// The Settings field a row reads and writes (const or not), as a captureless lambda.
#define CHT_FIELD(path)                                                                            \
    [](auto &s) -> auto &                                                                          \
    {                                                                                              \
        return s.path;                                                                             \
    }

// Why a value was refused: the warning's text, and its detail (what would be taken).
struct Refusal {
    std::string text, detail;
};

template <typename S> struct PropertyRow {
    const char *name;
    const char *nick;
    const char *blurb;
    std::function<GParamSpec *(
        const char *name, const char *nick, const char *blurb, GParamFlags flags)>
        spec;
    // Writes the value into the settings; returns false, saying why in `refusal`, when the
    // value is refused (the settings keep theirs). Empty for a read-only row.
    std::function<bool(S &settings, const GValue *value, Refusal *refusal)> set;
    // Reads the value out of the settings. Empty for a write-only or a counter row.
    std::function<void(const S &settings, GValue *value)> get;
    // A counter row's reading, from the element (not from the settings, no settings lock).
    std::function<void(GObject *element, GValue *value)> read;
    // The row's flags; 0 = the flags the table is installed with.
    GParamFlags flags = static_cast<GParamFlags>(0);

    // The same row with flags of its own (for example writable in READY only).
    PropertyRow withFlags(GParamFlags f) &&
    {
        flags = f;
        return std::move(*this);
    }
};

// The flags of a read-only counter.
inline constexpr GParamFlags kCounterFlags
    = static_cast<GParamFlags>(G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);

template <typename S> class PropertyTable
{
public:
    // Row i gets property id firstId + i.
    PropertyTable(std::vector<PropertyRow<S>> rows, guint firstId)
        : rows_(std::move(rows))
        , firstId_(firstId)
    {
    }

    // Installs every row with `flags` where the row has none of its own.
    void install(GObjectClass *klass, GParamFlags flags) const
    {
        for (std::size_t i = 0; i < rows_.size(); ++i) {
            const PropertyRow<S> &row = rows_[i];
            g_object_class_install_property(klass, firstId_ + static_cast<guint>(i),
                row.spec(row.name, row.nick, row.blurb, row.flags ? row.flags : flags));
        }
    }

    // The row of property `id`, or nullptr when the table does not hold it.
    const PropertyRow<S> *row(guint id) const
    {
        if (id < firstId_ || id - firstId_ >= rows_.size())
            return nullptr;
        return &rows_[id - firstId_];
    }

    const std::vector<PropertyRow<S>> &rows() const { return rows_; }
    // The first id after the table's.
    guint endId() const { return firstId_ + static_cast<guint>(rows_.size()); }

private:
    std::vector<PropertyRow<S>> rows_;
    guint firstId_;
};

namespace rows
{

template <typename S> const S &defaults()
{
    static const S d{};
    return d;
}

template <typename S, typename F>
using FieldType = std::remove_reference_t<decltype(std::declval<F>()(std::declval<S &>()))>;

// A number property (gint, guint or gdouble) over a field of any arithmetic type: `spec` is
// g_param_spec_int/uint/double, `read` and `write` the GValue's accessors of T.
template <typename S, typename T, typename F>
PropertyRow<S> numberRow(const char *name, const char *nick, const char *blurb, F field, T min,
    T max, GParamSpec *(*spec)(const char *, const char *, const char *, T, T, T, GParamFlags),
    T (*read)(const GValue *), void (*write)(GValue *, T))
{
    return {name, nick, blurb,
        [=](const char *n, const char *k, const char *b, GParamFlags flags) {
            return spec(n, k, b, min, max, static_cast<T>(field(defaults<S>())), flags);
        },
        [=](S &s, const GValue *v, Refusal *) {
            field(s) = static_cast<FieldType<S, F>>(read(v));
            return true;
        },
        [=](const S &s, GValue *v) { write(v, static_cast<T>(field(s))); }, {}};
}

template <typename S, typename F>
PropertyRow<S> intRow(
    const char *name, const char *nick, const char *blurb, F field, gint min, gint max)
{
    return numberRow<S, gint>(
        name, nick, blurb, field, min, max, g_param_spec_int, g_value_get_int, g_value_set_int);
}

template <typename S, typename F>
PropertyRow<S> uintRow(
    const char *name, const char *nick, const char *blurb, F field, guint min, guint max)
{
    return numberRow<S, guint>(
        name, nick, blurb, field, min, max, g_param_spec_uint, g_value_get_uint, g_value_set_uint);
}

template <typename S, typename F>
PropertyRow<S> doubleRow(
    const char *name, const char *nick, const char *blurb, F field, gdouble min, gdouble max)
{
    return numberRow<S, gdouble>(name, nick, blurb, field, min, max, g_param_spec_double,
        g_value_get_double, g_value_set_double);
}

template <typename S, typename F>
PropertyRow<S> boolRow(const char *name, const char *nick, const char *blurb, F field)
{
    return {name, nick, blurb,
        [=](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_boolean(n, k, b, field(defaults<S>()) ? TRUE : FALSE, flags);
        },
        [=](S &s, const GValue *v, Refusal *) {
            field(s) = g_value_get_boolean(v) != FALSE;
            return true;
        },
        [=](const S &s, GValue *v) { g_value_set_boolean(v, field(s) ? TRUE : FALSE); }, {}};
}

// What a string row does with an empty or NULL value.
enum class Empty { IsEmpty, IsDefault };

// A std::string property.
template <typename S, typename F>
PropertyRow<S> stringRow(
    const char *name, const char *nick, const char *blurb, F field, Empty empty = Empty::IsEmpty)
{
    return {name, nick, blurb,
        [=](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_string(n, k, b, field(defaults<S>()).c_str(), flags);
        },
        [=](S &s, const GValue *v, Refusal *) {
            const char *text = g_value_get_string(v);
            field(s) = text && *text        ? std::string(text)
                : empty == Empty::IsDefault ? field(defaults<S>())
                                            : std::string();
            return true;
        },
        [=](const S &s, GValue *v) { g_value_set_string(v, field(s).c_str()); }, {}};
}

// A string property parsed on the way in: `take(settings, text, refusal)` stores the text (and
// what it means) or refuses it; `show(settings)` is what reads back (nullptr: write-only).
template <typename S>
PropertyRow<S> parsedStringRow(const char *name, const char *nick, const char *blurb,
    const char *defaultText, std::function<bool(S &, const std::string &, Refusal *)> take,
    std::function<std::string(const S &)> show)
{
    PropertyRow<S> row{name, nick, blurb,
        [=](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_string(n, k, b, defaultText, flags);
        },
        [=](S &s, const GValue *v, Refusal *refusal) {
            const char *text = g_value_get_string(v);
            return take(s, text ? text : "", refusal);
        },
        {}, {}};
    if (show)
        row.get = [=](const S &s, GValue *v) { g_value_set_string(v, show(s).c_str()); };
    return row;
}

// An enum property whose GEnum values equal the field's.
template <typename S, typename F>
PropertyRow<S> enumRow(
    const char *name, const char *nick, const char *blurb, F field, GType (*type)())
{
    return {name, nick, blurb,
        [=](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_enum(
                n, k, b, type(), static_cast<gint>(field(defaults<S>())), flags);
        },
        [=](S &s, const GValue *v, Refusal *) {
            field(s) = static_cast<FieldType<S, F>>(g_value_get_enum(v));
            return true;
        },
        [=](const S &s, GValue *v) { g_value_set_enum(v, static_cast<gint>(field(s))); }, {}};
}

// A read-only counter: `spec` builds its GParamSpec (with kCounterFlags), `read` fills the
// value from the element.
template <typename S>
PropertyRow<S> counterRow(const char *name, const char *nick, const char *blurb,
    std::function<GParamSpec *(const char *, const char *, const char *, GParamFlags)> spec,
    std::function<void(GObject *, GValue *)> read)
{
    PropertyRow<S> row{name, nick, blurb, std::move(spec), {}, {}, std::move(read)};
    row.flags = kCounterFlags;
    return row;
}

// A guint64 counter from 0.
template <typename S>
PropertyRow<S> uint64Counter(
    const char *name, const char *nick, const char *blurb, std::function<guint64(GObject *)> read)
{
    return counterRow<S>(
        name, nick, blurb,
        [](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_uint64(n, k, b, 0, G_MAXUINT64, 0, flags);
        },
        [read](GObject *e, GValue *v) { g_value_set_uint64(v, read(e)); });
}

} // namespace rows

// An element's set_property and get_property when every property is its table's:
//   gobject_class->set_property = chtgst::setProperty<propertyTable, privOf>;
// `privOf(object)` is the element's private struct, with `settings` guarded by `settingsMutex`
// (a chtgst::Mutex), and
// `warnings` (a SettingWarnings) where a row may refuse a value: a refused value is warned
// about there; an id the table does not hold is GLib's invalid-property warning.
template <typename P, typename = void> struct HasWarnings : std::false_type {
};
template <typename P>
struct HasWarnings<P, std::void_t<decltype(std::declval<P &>().warnings)>> : std::true_type {
};

template <auto table, auto privOf>
void setProperty(GObject *object, guint id, const GValue *value, GParamSpec *pspec)
{
    auto *priv = privOf(object);
    using Priv = std::remove_pointer_t<decltype(priv)>;
    const auto *row = table().row(id);
    if (!row || !row->set) {
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
        return;
    }
    Refusal refusal;
    bool taken;
    {
        MutexLocker lock(priv->settingsMutex);
        taken = row->set(priv->settings, value, &refusal);
    }
    if constexpr (HasWarnings<Priv>::value) {
        if (!taken)
            priv->warnings.warn(GST_ELEMENT(object), refusal.text, refusal.detail);
    }
}

// Counter rows read without the settings lock (they take the element's own).
template <auto table, auto privOf>
void getProperty(GObject *object, guint id, GValue *value, GParamSpec *pspec)
{
    auto *priv = privOf(object);
    const auto *row = table().row(id);
    if (row && row->read) {
        row->read(object, value);
        return;
    }
    if (!row || !row->get) {
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
        return;
    }
    MutexLocker lock(priv->settingsMutex);
    row->get(priv->settings, value);
}

// An element whose properties are all its table's: the class's set/get go through the table,
// and the table's rows are installed with `flags`.
template <auto table, auto privOf> void installProperties(GObjectClass *klass, GParamFlags flags)
{
    klass->set_property = setProperty<table, privOf>;
    klass->get_property = getProperty<table, privOf>;
    table().install(klass, flags);
}

} // namespace chtgst
