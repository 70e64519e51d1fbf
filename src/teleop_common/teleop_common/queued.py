"""Taking every message already queued on a subscription, from within its callback."""


def queued(subscription, limit):
    """The (message, info) pairs queued on ``subscription`` now, at most ``limit``.

    rclpy's executor hands a callback one message per subscription and wait, each wrapped
    in a task: a topic faster than a node's loop (/clock at a real-time factor of 6 is 600
    messages/s, /odom 300) then arrives late and loses messages to its queue's depth. A
    callback that takes the rest of the queue keeps up. They are taken through the
    subscription's handle as rclpy's own executor and ``wait_for_message`` take them:
    rclpy has no public take().
    """
    for _ in range(limit):
        with subscription.handle:
            taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
        if taken is None:
            return
        yield taken
