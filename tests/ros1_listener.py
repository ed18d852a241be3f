"""Subscribes to a nav_msgs/OccupancyGrid topic on a ROS 1 master and keeps the last message in a
JSON file (written atomically), until interrupted: python3 ros1_listener.py TOPIC OUT.json"""
import json
import os
import sys

import rospy
from nav_msgs.msg import OccupancyGrid

topic, out = sys.argv[1], sys.argv[2]
count = 0


def on_map(m):
    global count
    count += 1
    doc = {"count": count, "seq": m.header.seq, "frame_id": m.header.frame_id,
           "width": m.info.width, "height": m.info.height, "resolution": m.info.resolution,
           "origin": [m.info.origin.position.x, m.info.origin.position.y], "data": list(m.data)}
    with open(out + ".tmp", "w") as f:
        json.dump(doc, f)
    os.replace(out + ".tmp", out)


rospy.init_node("gridfuse_test_listener", anonymous=True, disable_signals=False)
rospy.Subscriber(topic, OccupancyGrid, on_map, queue_size=100)
with open(out + ".ready", "w") as f:
    f.write("subscribed\n")
rospy.spin()
