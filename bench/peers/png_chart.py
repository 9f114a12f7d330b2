"""A grouped bar chart written straight to PNG (zlib + struct), so the peer benchmark needs no
plotting package. Bars on a log10 axis: the peers differ by more than 10x, and on a linear axis
the fast ones would be a few pixels tall."""
import math
import struct
import zlib

# 5x7 bitmap glyphs, one int per row, bit 4 = leftmost column. Lower case is drawn as upper case.
_FONT = {
    "0": (0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E), "1": (0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E),
    "2": (0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F), "3": (0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E),
    "4": (0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02), "5": (0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E),
    "6": (0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E), "7": (0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08),
    "8": (0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E), "9": (0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C),
    "A": (0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11), "B": (0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E),
    "C": (0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E), "D": (0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C),
    "E": (0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F), "F": (0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10),
    "G": (0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F), "H": (0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11),
    "I": (0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E), "J": (0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C),
    "K": (0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11), "L": (0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F),
    "M": (0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11), "N": (0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11),
    "O": (0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E), "P": (0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10),
    "Q": (0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D), "R": (0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11),
    "S": (0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E), "T": (0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04),
    "U": (0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E), "V": (0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04),
    "W": (0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A), "X": (0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11),
    "Y": (0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04), "Z": (0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F),
    " ": (0,) * 7, ".": (0, 0, 0, 0, 0, 0x0C, 0x0C), ",": (0, 0, 0, 0, 0x0C, 0x04, 0x08),
    "-": (0, 0, 0, 0x1F, 0, 0, 0), "+": (0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0), "=": (0, 0, 0x1F, 0, 0x1F, 0, 0),
    ":": (0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0), "_": (0, 0, 0, 0, 0, 0, 0x1F),
    "(": (0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02), ")": (0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08),
    "/": (0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10), "%": (0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03),
    "?": (0x0E, 0x11, 0x01, 0x02, 0x04, 0, 0x04), "!": (0x04, 0x04, 0x04, 0x04, 0x04, 0, 0x04),
}
_UNKNOWN = (0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F)

WHITE, BLACK, GRID, RED = (255, 255, 255), (20, 20, 20), (225, 225, 225), (200, 30, 30)
PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (148, 103, 189), (140, 86, 75), (227, 119, 194),
           (127, 127, 127), (188, 189, 34)]


class Canvas:
    def __init__(self, width, height):
        self.width, self.height = width, height
        self.pixels = bytearray(WHITE * (width * height))

    def rect(self, x0, y0, x1, y1, color):
        x0, x1 = max(0, int(x0)), min(self.width, int(x1))
        y0, y1 = max(0, int(y0)), min(self.height, int(y1))
        row = bytes(color) * max(0, x1 - x0)
        for y in range(y0, y1):
            start = (y * self.width + x0) * 3
            self.pixels[start:start + len(row)] = row

    def text(self, x, y, string, color=BLACK, scale=2):
        for i, ch in enumerate(string.upper()):
            glyph = _FONT.get(ch, _UNKNOWN)
            gx = x + i * 6 * scale
            for r, bits in enumerate(glyph):
                for c in range(5):
                    if bits >> (4 - c) & 1:
                        self.rect(gx + c * scale, y + r * scale, gx + (c + 1) * scale, y + (r + 1) * scale, color)

    @staticmethod
    def text_width(string, scale=2):
        return len(string) * 6 * scale - scale

    def png(self):
        raw = b"".join(b"\x00" + bytes(self.pixels[y * self.width * 3:(y + 1) * self.width * 3])
                       for y in range(self.height))

        def chunk(kind, data):
            return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

        header = struct.pack(">IIBBBBB", self.width, self.height, 8, 2, 0, 0, 0)  # 8-bit RGB
        return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) +
                chunk(b"IEND", b""))


def bar_chart(path, title, groups, series):
    """groups: x-axis labels; series: [(name, [value or None per group], [flag text per group])].

    A missing value leaves a gap; a non-empty flag (e.g. "WRONG") is printed in red above the bar."""
    values = [v for _, vs, _ in series for v in vs if v]
    lo = 10 ** math.floor(math.log10(min(values))) if values else 1.0
    hi = 10 ** math.ceil(math.log10(max(values) * 1.05)) if values else 10.0
    hi = max(hi, lo * 10)
    legend_w = max([Canvas.text_width(name) for name, _, _ in series] + [0]) + 50
    bar_w, gap = 44, 60
    plot_w = max(300, len(groups) * (len(series) * bar_w + gap))
    left, top, bottom = 80, 60, 50
    width, height = left + plot_w + 30 + legend_w, 460
    plot_h = height - top - bottom
    canvas = Canvas(width, height)
    canvas.text(left, 10, title, scale=2)

    def y_of(value):
        return top + plot_h * (1 - (math.log10(value) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)))

    decade = lo
    while decade <= hi * 1.0001:
        for m in (1, 2, 5):
            v = decade * m
            if lo <= v <= hi * 1.0001:
                y = int(y_of(v))
                canvas.rect(left, y, left + plot_w, y + 1, GRID if m != 1 else (190, 190, 190))
                label = f"{v:g}"
                canvas.text(left - 8 - Canvas.text_width(label), y - 7, label)
        decade *= 10
    canvas.text(8, top - 22, "MS (LOG)", scale=2)
    canvas.rect(left, top, left + 2, top + plot_h, BLACK)
    canvas.rect(left, top + plot_h, left + plot_w, top + plot_h + 2, BLACK)

    group_w = plot_w / max(1, len(groups))
    for g, label in enumerate(groups):
        x0 = left + g * group_w + (group_w - len(series) * bar_w) / 2
        for s, (_, vals, flags) in enumerate(series):
            value = vals[g]
            if not value:
                continue
            color = PALETTE[s % len(PALETTE)]
            bx = x0 + s * bar_w
            y = y_of(max(value, lo))
            canvas.rect(bx + 4, y, bx + bar_w - 4, top + plot_h, color)
            text = f"{value:.0f}" if value >= 100 else f"{value:.3g}"
            canvas.text(int(bx + bar_w / 2 - Canvas.text_width(text, 1) / 2), int(y) - 10, text, scale=1)
            if flags[g]:
                canvas.text(int(bx + bar_w / 2 - Canvas.text_width(flags[g], 1) / 2), int(y) - 20, flags[g], RED, 1)
        canvas.text(int(left + g * group_w + group_w / 2 - Canvas.text_width(label) / 2), top + plot_h + 14, label)

    lx = left + plot_w + 30
    for s, (name, _, _) in enumerate(series):
        y = top + 10 + s * 26
        canvas.rect(lx, y, lx + 16, y + 16, PALETTE[s % len(PALETTE)])
        canvas.text(lx + 24, y + 1, name)
    with open(path, "wb") as f:
        f.write(canvas.png())
