"""Scene bags: standard rosbag2 MCAP folders (see rosbag2.py) and the scene topics (scenebag.py)."""
from .rosbag2 import BagError, BagMessage, BagReader, BagWriter, message_definition, repair_bag, sensor_qos_profile

__all__ = ["BagError", "BagMessage", "BagReader", "BagWriter", "message_definition", "repair_bag", "sensor_qos_profile"]
