"""Message, service and action types with ROS 1 names and fields.

Each type is a frozen dataclass whose `_type` is the ROS type name and whose
`_slot_types` are the ROS field types, in field order, so the ROS adapter maps
them one to one onto genpy classes. Messages are immutable: one object can be
delivered to many subscribers safely.
"""

from cyborg.msgs.base import ActionSpec, Message, MessageError, ServiceSpec

__all__ = ["ActionSpec", "Message", "MessageError", "ServiceSpec"]
