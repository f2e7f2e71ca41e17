#!/usr/bin/env python3
"""Draws docs/img/architecture.svg: the processes of uavplan and the DDS
topics between them (docs/topics.md has each topic's type and QoS). Run it
after a topic changes: python3 docs/img/architecture.py > docs/img/architecture.svg"""

W, H = 1200, 720
BOXES = {  # name: (x, y, w, h, fill, title, subtitle)
    "gcs": (20, 255, 190, 150, "#e3f2fd", "uavplan", "the GCS client:\nplan, status,\nset-default-planner"),
    "world": (480, 60, 250, 86, "#f1f8e9", "uavplan-world-model", "the world, latched, versioned"),
    "est": (480, 280, 250, 106, "#fff3e0", "uavplan-energy-estimator", "admits, assigns islands,\nscores, one result each"),
    "cmp": (480, 570, 250, 86, "#f3e5f5", "uavplan-comparator", "OMPL RRT* at the same wall time"),
    "p1": (950, 200, 220, 64, "#e0f2f1", "uavplan-planner 1", "K islands (GEPSO, PSO, ...)"),
    "p2": (950, 300, 220, 64, "#e0f2f1", "uavplan-planner 2", "K islands"),
    "p3": (950, 400, 220, 64, "#e0f2f1", "uavplan-planner N", "K islands"),
}
INK, POOL = "#37474f", "#00897b"


def esc(t):
    return t.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def box(key):
    x, y, w, h, fill, title, sub = BOXES[key]
    out = [f'<rect x="{x}" y="{y}" width="{w}" height="{h}" rx="10" fill="{fill}" stroke="#455a64" '
           f'stroke-width="1.5"/>', f'<text x="{x + w / 2}" y="{y + 25}" class="title">{esc(title)}</text>']
    for i, line in enumerate(sub.split("\n")):
        out.append(f'<text x="{x + w / 2}" y="{y + 46 + 16 * i}" class="sub">{esc(line)}</text>')
    return out


def line(points, colour=INK, dash=False, head=True):
    d = " ".join(("M" if i == 0 else "L") + f"{x},{y}" for i, (x, y) in enumerate(points))
    return [f'<path d="{d}" fill="none" stroke="{colour}" stroke-width="1.6"'
            + (' stroke-dasharray="6,4"' if dash else "") + (' marker-end="url(#head)"' if head else "") + "/>"]


def label(x, y, text, anchor="start"):
    return [f'<text x="{x}" y="{y}" class="topic" text-anchor="{anchor}">{esc(text)}</text>']


def main():
    s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
         'font-family="DejaVu Sans, Arial, sans-serif">',
         f'<defs><marker id="head" markerWidth="10" markerHeight="8" refX="9" refY="4" orient="auto">'
         f'<path d="M0,0 L10,4 L0,8 z" fill="{INK}"/></marker></defs>',
         '<style>.title{font-size:15px;font-weight:bold;text-anchor:middle;fill:#263238}'
         '.sub{font-size:12px;text-anchor:middle;fill:#455a64}.topic{font-size:11.5px;fill:#263238;'
         'font-family:"DejaVu Sans Mono",monospace}.note{font-size:12.5px;fill:#546e7a}</style>',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         '<text x="20" y="28" class="note">The processes and the DDS topics between them (every name starts '
         'uavplan/); an arrow points from the writers to the readers.</text>']
    s.append(f'<rect x="930" y="160" width="260" height="330" rx="14" fill="none" stroke="{POOL}" '
             'stroke-width="1.5" stroke-dasharray="5,4"/>')
    s.append(f'<text x="1060" y="182" class="sub" style="font-weight:bold;fill:{POOL}">the planner pool</text>')
    for k in BOXES:
        s += box(k)
    # the client and the world model
    s += line([(160, 255), (160, 90), (480, 90)]) + label(172, 82, "world/set, clearance/request")
    s += line([(480, 120), (190, 120), (190, 255)]) + label(202, 140, "world/set_reply, clearance/reply")
    # the latched world: estimator, comparator (and the client)
    s += line([(605, 146), (605, 280)]) + label(615, 220, "worlds (latched, by content)")
    s += line([(730, 103), (800, 103), (800, 613), (730, 613)]) + label(810, 560, "world")
    # the client and the estimator
    s += line([(210, 305), (480, 305)]) + label(222, 297, "plan/request, plan/cancel,")
    s += label(222, 322, "pool/set_default")
    s += line([(480, 360), (210, 360)]) + label(222, 352, "plan/result, plan/status,")
    s += label(222, 377, "pool/default")
    # the estimator and the pool
    s += line([(730, 300), (950, 232)]) + label(770, 262, "plan/assignment")
    s += line([(950, 332), (730, 332)]) + label(760, 325, "plan/candidate")
    s += line([(950, 432), (730, 372)]) + label(770, 418, "pool/status")
    # the migrant ring
    s += line([(1060, 264), (1060, 300)], POOL) + line([(1060, 364), (1060, 400)], POOL)
    s.append(f'<path d="M1170,432 C1200,432 1200,232 1170,232" fill="none" stroke="{POOL}" stroke-width="1.6" '
             'marker-end="url(#head)"/>')
    s += label(1180, 512, "plan/migrants (ring)", "end")
    # feedback from the islands to the client
    s += line([(1010, 464), (1010, 520), (110, 520), (110, 405)], dash=True)
    s += label(250, 512, "plan/feedback (best effort, 20 Hz), pool/status")
    # the comparator
    s += line([(60, 405), (60, 640), (480, 640)]) + label(72, 632, "plan/request")
    s += line([(480, 595), (160, 595), (160, 405)]) + label(172, 587, "compare/report")
    s += line([(605, 386), (605, 570)]) + label(615, 470, "plan/result")
    s.append('<text x="20" y="682" class="note">Also: service/status, the heartbeats of the world model, '
             'estimator and comparator (every 250 ms), for uavplan status. The latched world and plan/cancel '
             'have more readers than drawn: docs/topics.md.</text>')
    s.append('<text x="20" y="704" class="note">uavplan-discovery-server (optional; two back each other up) '
             'carries no data: it introduces the participants on networks without multicast.</text>')
    s.append("</svg>")
    print("\n".join(s))


if __name__ == "__main__":
    main()
