"""Object poses from an ordinary camera: fiducial tags (AprilTag 36h11) stuck on the objects.

- `config`: camera.yaml (intrinsics in ROS camera_info layout + the camera pose X_WC) and tags.yaml
  (tag id, size, pose X_OT on its object), pydantic models with the project's error rules;
- `tracker`: detection (OpenCV ArUco), per-tag pose by IPPE, fusion of every visible tag of an object,
  outlier rejection, temporal filtering; "not seen" when no tag of an object is usable;
- `sources`: frames from a video file, a device (OpenCV VideoCapture) or a RealSense (optional);
- `video`: a whole video tracked into world-frame pose tracks (the input of `record-demo --from-video`);
- `synth`: rendered test videos of the scripted demonstrator with tagged boxes and their ground truth.

OpenCV (`pip install extretarget[perception]`) is imported only inside these modules' functions.
"""


def require_opencv():
    """cv2, or a one-line error saying how to get it (the CLI prints it, exit 2)."""
    try:
        import cv2
    except ImportError:
        raise ValueError("the tag tracker needs OpenCV (the perception extra): pip install opencv-python-headless") from None
    return cv2
