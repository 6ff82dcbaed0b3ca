"""Times at the qstrr API.

The knowledge base keeps int64 nanoseconds since the Unix epoch (UTC) and speaks
google.protobuf.Timestamp. The wrapper accepts, wherever it takes a time:

- an ``int`` (anything with ``__index__`` but ``bool``): nanoseconds since the epoch;
- a ``datetime.datetime``: aware ones are converted to UTC, naive ones are taken as UTC;
- a :class:`Time` (what the wrapper returns), which keeps its nanoseconds exactly.

It returns :class:`Time`, a UTC ``datetime`` whose ``.ns`` is the exact nanosecond count
(``datetime`` itself stops at microseconds).
"""

import datetime as _dt
import operator as _operator
import time as _clock

from google.protobuf import timestamp_pb2 as _timestamp_pb2

_NS_PER_S = 1_000_000_000
_EPOCH = _dt.datetime(1970, 1, 1, tzinfo=_dt.timezone.utc)


class Time(_dt.datetime):
    """A UTC datetime from the knowledge base, with its nanoseconds kept in ``.ns``.

    Comparison and hashing are those of ``datetime`` (microsecond resolution); compare ``.ns``
    when nanoseconds matter. Arithmetic gives a Time whose ``.ns`` is derived from its datetime
    fields again.
    """

    __slots__ = ("_ns",)

    @classmethod
    def from_ns(cls, ns):
        """The Time of ``ns`` nanoseconds since the Unix epoch."""
        ns = _operator.index(ns)
        seconds, rest = divmod(ns, _NS_PER_S)
        d = _EPOCH + _dt.timedelta(seconds=seconds, microseconds=rest // 1000)
        t = cls(d.year, d.month, d.day, d.hour, d.minute, d.second, d.microsecond,
                tzinfo=_dt.timezone.utc)
        t._ns = ns
        return t

    @property
    def ns(self):
        """Nanoseconds since the Unix epoch, exact."""
        try:
            return self._ns
        except AttributeError:
            return _datetime_to_ns(self)

    @property
    def nanosecond(self):
        """The nanoseconds within the microsecond (0..999), as in pandas."""
        return self.ns % 1000

    def __repr__(self):
        return f"qstrr.Time({self.isoformat_ns()!r})"

    def isoformat_ns(self):
        """RFC 3339 in UTC with all nine digits: '2026-01-02T03:04:05.123456789Z'."""
        frac = self.ns % _NS_PER_S
        return self.strftime("%Y-%m-%dT%H:%M:%S") + f".{frac:09d}Z"


def _datetime_to_ns(value):
    if value.tzinfo is None or value.tzinfo.utcoffset(value) is None:
        value = value.replace(tzinfo=_dt.timezone.utc)
    delta = value - _EPOCH
    return (delta.days * 86400 + delta.seconds) * _NS_PER_S + delta.microseconds * 1000


def to_ns(value):
    """Nanoseconds since the epoch of a time as the wrapper accepts it (see the module doc).

    Raises TypeError for anything else (floats included: seconds or nanoseconds would be a
    guess).
    """
    if isinstance(value, Time):
        return value.ns
    if isinstance(value, _dt.datetime):
        return _datetime_to_ns(value)
    if isinstance(value, bool):
        raise TypeError("a time is a datetime or int nanoseconds, not a bool")
    try:
        return _operator.index(value)
    except TypeError:
        raise TypeError(
            f"a time is a datetime or int nanoseconds since the epoch, not {type(value).__name__}"
        ) from None


def to_timestamp(value, out=None):
    """A google.protobuf.Timestamp for a time (written into ``out`` when given)."""
    ns = to_ns(value)
    ts = out if out is not None else _timestamp_pb2.Timestamp()
    ts.seconds, ts.nanos = divmod(ns, _NS_PER_S)
    return ts


def set_time(message, field, value):
    """Sets ``message.<field>`` to ``value``'s Timestamp; leaves it unset for None."""
    if value is not None:
        to_timestamp(value, getattr(message, field))


def from_timestamp(ts):
    """The Time of a Timestamp."""
    return Time.from_ns(ts.seconds * _NS_PER_S + ts.nanos)


def field_time(message, field):
    """The Time of ``message.<field>``, or None when the field is unset."""
    if not message.HasField(field):
        return None
    return from_timestamp(getattr(message, field))


def now():
    """The current wall-clock time as a Time."""
    return Time.from_ns(_clock.time_ns())
