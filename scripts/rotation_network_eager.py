#!/usr/bin/python3
"""The cascaded-attention rotation network in PyTorch-Python eager mode (Debian python3-torch), written
independently of the LibTorch C++ modules but with the same parameter names, so that it loads the weights
the C++ code saves (torch::save archives load with torch.jit.load). Used by bench_python_comparison:

    scripts/rotation_network_eager.py DIR THREADS

reads DIR/weights.pt(.json), DIR/images{1,2}.f32 and DIR/cpp_output.f32 that the C++ side wrote, times the
forward pass on the same inputs, counts its FLOPs with the profiler, and writes DIR/python.json.
"""
import json
import math
import sys
import time
from pathlib import Path

import torch
import torch.nn.functional as F
from torch import nn


class PreActBottleneck(nn.Module):
    def __init__(self, in_channels, planes, stride):
        super().__init__()
        self.bn1 = nn.BatchNorm2d(in_channels)
        self.conv1 = nn.Conv2d(in_channels, planes, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.conv2 = nn.Conv2d(planes, planes, 3, stride=stride, padding=1, bias=False)
        self.bn3 = nn.BatchNorm2d(planes)
        self.conv3 = nn.Conv2d(planes, 4 * planes, 1, bias=False)
        self.shortcut = (nn.Conv2d(in_channels, 4 * planes, 1, stride=stride, bias=False)
                         if stride != 1 or in_channels != 4 * planes else None)

    def forward(self, x):
        a = F.relu(self.bn1(x))
        skip = self.shortcut(a) if self.shortcut is not None else x
        h = self.conv2(F.relu(self.bn2(self.conv1(a))))
        return self.conv3(F.relu(self.bn3(h))) + skip


class ConvBnElu(nn.Module):
    def __init__(self, in_channels, out_channels, kernel):
        super().__init__()
        self.conv = nn.Conv2d(in_channels, out_channels, kernel, padding=(kernel - 1) // 2)
        self.bn = nn.BatchNorm2d(out_channels)

    def forward(self, x):
        return F.elu(self.bn(self.conv(x)))


def stage(in_channels, planes, blocks, stride):
    return nn.Sequential(*[PreActBottleneck(in_channels if k == 0 else 4 * planes, planes, stride if k == 0 else 1)
                           for k in range(blocks)])


class Backbone(nn.Module):
    def __init__(self, c):
        super().__init__()
        p, b = c["stage_planes"], c["stage_blocks"]
        self.stem = nn.Conv2d(3, c["stem_channels"], 7, stride=2, padding=3, bias=False)
        self.stem_bn = nn.BatchNorm2d(c["stem_channels"])
        self.stage1 = stage(c["stem_channels"], p[0], b[0], 1)
        self.stage2 = stage(4 * p[0], p[1], b[1], 2)
        self.stage3 = stage(4 * p[1], p[2], b[2], 2)
        channels = 4 * p[2]
        self.ups = c["upsampling_stages"]
        if self.ups >= 1:
            self.upconv4, self.iconv4 = ConvBnElu(channels, 4 * p[1], 3), ConvBnElu(4 * p[1], 4 * p[1], 3)
            channels = 4 * p[1]
        if self.ups >= 2:
            self.upconv3, self.iconv3 = ConvBnElu(channels, 4 * p[0], 3), ConvBnElu(4 * p[0], 4 * p[0], 3)
            channels = 4 * p[0]
        self.outconv = ConvBnElu(channels, c["feature_channels"], 1)

    def forward(self, x):
        x = F.max_pool2d(F.relu(self.stem_bn(self.stem(x))), 3, 2, 1)
        x = self.stage3(self.stage2(self.stage1(x)))
        up = lambda t: F.interpolate(t, scale_factor=2.0, mode="bilinear", align_corners=True)
        if self.ups >= 1:
            x = self.iconv4(self.upconv4(up(x)))
        if self.ups >= 2:
            x = self.iconv3(self.upconv3(up(x)))
        return self.outconv(x)


class PositionalEncoding(nn.Module):
    def __init__(self, size, dim):
        super().__init__()
        self.size = size
        self.rows, self.columns = nn.Embedding(size, dim // 2), nn.Embedding(size, dim // 2)

    def forward(self):
        k = torch.arange(self.size * self.size)
        return torch.cat([self.rows(k // self.size), self.columns(k % self.size)], 1).unsqueeze(1)


class CrossEncoderLayer(nn.Module):
    """Post-norm encoder layer whose tokens attend only to the other image's tokens."""

    def __init__(self, dim, heads, ffn, dropout):
        super().__init__()
        self.attention = nn.MultiheadAttention(dim, heads, dropout=dropout)
        self.linear1, self.linear2 = nn.Linear(dim, ffn), nn.Linear(ffn, dim)
        self.norm1, self.norm2 = nn.LayerNorm(dim), nn.LayerNorm(dim)

    def after(self, tokens, attended):
        x = self.norm1(tokens + attended)
        return self.norm2(x + self.linear2(F.relu(self.linear1(x))))

    def forward(self, t1, t2):
        a1 = self.attention(t1, t2, t2, need_weights=False)[0]
        a2 = self.attention(t2, t1, t1, need_weights=False)[0]
        return self.after(t1, a1), self.after(t2, a2)


class CrossEncoder(nn.Module):
    def __init__(self, layers, dim, heads, ffn, dropout):
        super().__init__()
        self.layers = nn.ModuleList([CrossEncoderLayer(dim, heads, ffn, dropout) for _ in range(layers)])

    def forward(self, t1, t2):
        for layer in self.layers:
            t1, t2 = layer(t1, t2)
        return t1, t2


def decoder(c, layers):
    layer = nn.TransformerDecoderLayer(c["model_dim"], c["num_heads"], c["decoder_ffn_dim"], c["dropout"])
    return nn.TransformerDecoder(layer, layers)


class RotationNetwork(nn.Module):
    def __init__(self, c):
        super().__init__()
        d = c["model_dim"]
        size = c["image_size"] * (1 << c["upsampling_stages"]) // 16
        self.backbone = Backbone(c)
        self.projection = nn.Conv2d(c["feature_channels"], d, 1)
        self.positional_encoding = PositionalEncoding(size, d)
        self.decoder0 = decoder(c, c["decoder0_layers"])
        self.image_identity = nn.Parameter(torch.zeros(2, 1, 1, d))
        self.encoder = CrossEncoder(c["encoder_layers"], d, c["num_heads"], c["encoder_ffn_dim"], c["dropout"])
        self.quaternion_query = nn.Parameter(torch.zeros(1, 1, 4))
        self.query_embedding = nn.Linear(4, d)
        self.decoder1, self.decoder2 = decoder(c, c["cascade_layers"]), decoder(c, c["cascade_layers"])
        self.head1, self.head2 = nn.Linear(d, c["head_hidden_dim"]), nn.Linear(c["head_hidden_dim"], 4)

    def embed(self, images):
        return self.projection(self.backbone(images)).flatten(2).permute(2, 0, 1) + self.positional_encoding()

    def forward(self, images1, images2):
        t1, t2 = self.embed(images1), self.embed(images2)
        d1 = self.decoder0(t1, t2) + self.image_identity[0]
        d2 = self.decoder0(t2, t1) + self.image_identity[1]
        e1, e2 = self.encoder(d1, d2)
        encoded = torch.cat([e1, e2], 0)
        query = self.query_embedding(self.quaternion_query).expand(1, images1.shape[0], -1)
        refined = self.decoder1(encoded, query)
        q = self.head2(F.relu(self.head1(self.decoder2(query, refined).squeeze(0))))
        return q / q.norm(dim=1, keepdim=True).clamp_min(1e-12)


def read_floats(path, shape):
    return torch.from_file(str(path), size=math.prod(shape), dtype=torch.float32).view(*shape).clone()


def main():
    folder, threads = Path(sys.argv[1]), int(sys.argv[2])
    torch.set_num_threads(threads)
    meta = json.loads((folder / "cpp.json").read_text())
    config = json.loads((folder / "weights.pt.json").read_text())["config"]
    network = RotationNetwork(config)
    saved = torch.jit.load(str(folder / "weights.pt"))
    state = {name: value for name, value in saved.named_parameters()}
    state.update({name: value for name, value in saved.named_buffers()})
    network.load_state_dict(state, strict=True)
    network.eval()
    batch, size = meta["batch"], config["image_size"]
    images1 = read_floats(folder / "images1.f32", (batch, 3, size, size))
    images2 = read_floats(folder / "images2.f32", (batch, 3, size, size))
    cpp_output = read_floats(folder / "cpp_output.f32", (batch, 4))
    with torch.no_grad():
        output = network(images1, images2)
        start = time.perf_counter()
        for _ in range(meta["repeats"]):
            network(images1, images2)
        seconds = (time.perf_counter() - start) / meta["repeats"]
        with torch.profiler.profile(with_flops=True) as profile:
            network(images1, images2)
    flops = sum(event.flops for event in profile.key_averages() if event.flops)
    # The sign of a quaternion is arbitrary, but both implementations compute the same one.
    difference = (output - cpp_output).abs().max().item()
    (folder / "python.json").write_text(json.dumps({
        "ms_per_pair": 1000.0 * seconds / batch, "max_abs_difference": difference,
        "flops_per_pair": flops / batch, "torch_version": torch.__version__}))


if __name__ == "__main__":
    main()
