"""--animate: the drop as a GIF (Pillow, no external encoder) from one model's span outputs.

Each frame (every FRAME_STEP_S by default) draws the deflected deck, the supports, the wheels,
the tires and suspensions as springs and the body, with the time and both tire forces. The
vertical motion is exaggerated by VERTICAL_SCALE (said on every frame): a drop moves the deck by
centimetres on a span of tens of metres. The axes, ticks and supports are drawn once; each
frame redraws only the moving parts over them (blitting: matplotlib's animation writer drew
every frame twice in full, 0.2 s a frame).
"""

import numpy as np

FRAME_STEP_S = 0.01
VERTICAL_SCALE = 5.0   # deck and vehicle alike, so that the tires' drawn lengths stay true to scale x 5
WHEEL_RADIUS_M = 0.5
BODY_LEVEL_M = 1.5
FRAMES_PER_SECOND = 25


def frame_times_s(response, frame_step_s: float = FRAME_STEP_S) -> np.ndarray:
    """The sample times of the frames: one per frame_step_s from the start to the end of the run."""
    count = int(np.floor(response.time_s[-1] / frame_step_s + 1e-9)) + 1
    wanted = np.arange(count) * frame_step_s
    return np.unique(np.searchsorted(response.time_s, wanted - 1e-12).clip(0, len(response.time_s) - 1))


def _spring(x, bottom, top, turns=5, width=0.25):
    """A zig-zag from (x, bottom) to (x, top)."""
    levels = np.linspace(bottom, top, 2 * turns + 3)
    offsets = np.concatenate([[0.0], width * np.resize([1.0, -1.0], 2 * turns + 1), [0.0]])
    return x + offsets, levels


def write_animation(path, response, params, frame_step_s: float = FRAME_STEP_S) -> int:
    """Write the GIF of one model's drop; returns the number of frames."""
    span, vehicle = response.span, response.span.vehicle_m if response.span is not None else None
    if vehicle is None:
        raise ValueError(f"{response.model}: --animate needs the vehicle's motion (span outputs of an engine)")
    frames = frame_times_s(response, frame_step_s)
    rear, front = params.rear_axle_x_m, params.front_axle_x_m
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    figure, axes = plt.subplots(figsize=(9, 3.6), dpi=80)
    deck, = axes.plot([], [], color="0.3", lw=3, animated=True)
    parts = {name: axes.plot([], [], color=colour, lw=lw, animated=True)[0] for name, colour, lw in (
        ("front_tire", "k", 1), ("rear_tire", "k", 1), ("front_suspension", "tab:green", 1),
        ("rear_suspension", "tab:green", 1), ("body", "tab:blue", 6))}
    wheels = {axle: axes.plot([], [], "o", color="0.2", ms=11, animated=True)[0] for axle in ("front", "rear")}
    label = axes.text(0.01, 0.97, "", transform=axes.transAxes, va="top", family="monospace", fontsize=8,
                      animated=True)
    axes.plot([0, span.stations_m[-1]], [-0.35, -0.35], "^", color="0.4", ms=10)
    low = -VERTICAL_SCALE * max(float(span.deflection_m.max()), max(float(v.max()) for v in vehicle.values())) - 0.6
    high = BODY_LEVEL_M + 0.6 - VERTICAL_SCALE * min(float(v.min()) for v in vehicle.values())
    axes.set(xlim=(-1, span.stations_m[-1] + 1), ylim=(low, high),
             xlabel="x [m]", ylabel=f"height [m], motion x {VERTICAL_SCALE:g}")
    axes.set_title(f"{response.model}, h = {response.height_m:g} m", fontsize=9)
    def up(values):  # down-positive displacements to exaggerated heights
        return -VERTICAL_SCALE * np.asarray(values)

    def draw(k):
        deck.set_data(span.stations_m, up(span.deflection_m[k]))
        for axle, x in (("front", front), ("rear", rear)):
            deck_y = float(up(np.interp(x, span.stations_m, span.deflection_m[k])))
            wheel_y = WHEEL_RADIUS_M + float(up(vehicle[f"{axle}_wheel_m"][k]))
            body_y = BODY_LEVEL_M + float(up(vehicle[f"body_{axle}_m"][k]))
            wheels[axle].set_data([x], [wheel_y])
            parts[f"{axle}_tire"].set_data(*_spring(x, deck_y, wheel_y - WHEEL_RADIUS_M / 4))
            parts[f"{axle}_suspension"].set_data(*_spring(x, wheel_y + WHEEL_RADIUS_M / 4, body_y))
        parts["body"].set_data([rear - 1.0, front + 1.0], np.interp(
            [rear - 1.0, front + 1.0], [rear, front],
            [BODY_LEVEL_M + float(up(vehicle["body_rear_m"][k])), BODY_LEVEL_M + float(up(vehicle["body_front_m"][k]))]))
        label.set_text(f"t = {response.time_s[k]:6.3f} s   front tire {response.front_tire_force_N[k] / 1e3:7.1f} kN   "
                       f"rear tire {response.rear_tire_force_N[k] / 1e3:7.1f} kN")
        return [deck, label, *parts.values(), *wheels.values()]

    figure.tight_layout()  # the axis labels inside the frame
    canvas = figure.canvas
    canvas.draw()  # the still parts (the moving ones are animated: left out)
    background = canvas.copy_from_bbox(figure.bbox)
    images = []
    for k in frames:
        canvas.restore_region(background)
        for artist in draw(k):
            axes.draw_artist(artist)
        pixels = np.asarray(canvas.buffer_rgba())
        # one palette for every frame, the first's (the same few colours throughout): no median cut per frame
        images.append(Image.fromarray(pixels[..., :3]).quantize(palette=images[0], dither=Image.Dither.NONE) if images
                      else Image.fromarray(pixels).convert("P", palette=Image.Palette.ADAPTIVE))
    plt.close(figure)
    images[0].save(str(path), save_all=True, append_images=images[1:], duration=int(1000 / FRAMES_PER_SECOND), loop=0)
    return len(frames)
