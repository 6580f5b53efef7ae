"""Convert dlib's face recognition ResNet (dlib_face_recognition_resnet_model_v1.dat, package
face-recognition-models) to an equivalent torch module, exported to ONNX by prepare_models.

dlib's own CPU inference (dlib-bin is built without BLAS) takes 50-130 ms per face here; onnxruntime runs the
same network in a fraction of that. The .dat is dlib's binary serialization: layers appear in forward order;
each `con_4` record carries its params tensor (filters then biases, raw little-endian float32), filter count,
kernel size, strides and paddings, each `affine_` record gamma then beta, `fc_2` the 256x128 weight matrix.
The architecture (dlib's dnn_face_recognition_ex.cpp) is: conv7x7/2 affine relu maxpool3/2, residual blocks
[32 x3, 64 down + x3, 128 down + x2, 256 down + x2, 256 down], global average, fc 128. A down block adds the
2x2/2 average pool of its input to the block output, zero-padding channels and rows/columns at the end
(dlib's add_prev). prepare_models checks the ONNX output against dlib's compute_face_descriptor.
Input: the 150x150 RGB chip from dlib.get_face_chip, (pixel - mean) / 256.
"""
import numpy as np

INPUT_MEAN_RGB = (122.782, 117.001, 104.298)


def _int(buf, pos):
    h = buf[pos]
    size, neg = h & 0x0F, h & 0x80
    v = int.from_bytes(buf[pos + 1:pos + 1 + size], 'little')
    return (-v if neg else v), pos + 1 + size


def _tensor(buf, pos):
    ver, pos = _int(buf, pos)
    if ver != 2:
        raise ValueError('unexpected dlib tensor version %d at %d' % (ver, pos))
    dims = []
    for _ in range(4):
        d, pos = _int(buf, pos)
        dims.append(d)
    n = int(np.prod(dims))
    data = np.frombuffer(buf, '<f4', count=n, offset=pos).astype(np.float32)
    return data, dims, pos + 4 * n


def _find_records(buf):
    """[(offset after the name, name)] of the parameter-carrying layer records, in file order."""
    import re
    out = []
    for m in re.finditer(rb'\x01([\x04-\x10])(con_4|affine_|fc_2|max_pool_2|avg_pool_2)', buf):
        if m.group(1)[0] == len(m.group(2)):
            out.append((m.end(), m.group(2).decode()))
    return out


def parse(path):
    buf = open(path, 'rb').read()
    convs, affines, fc, pools = [], [], None, []
    for pos, name in _find_records(buf):
        if name == 'con_4':
            params, _, pos = _tensor(buf, pos)
            vals = []
            for _ in range(7):   # num_filters, nr, nc, stride_y, stride_x, padding_y, padding_x
                v, pos = _int(buf, pos)
                vals.append(v)
            nf, nr, nc, sy, sx, py, px = vals
            k = (params.size - nf) // (nf * nr * nc)
            if nf * k * nr * nc + nf != params.size:
                raise ValueError('con_4 params size mismatch')
            convs.append({'w': params[:nf * k * nr * nc].reshape(nf, k, nr, nc), 'b': params[nf * k * nr * nc:],
                          'stride': (sy, sx), 'pad': (py, px)})
        elif name == 'affine_':
            params, _, pos = _tensor(buf, pos)
            half = params.size // 2
            affines.append((params[:half], params[half:]))
        elif name == 'fc_2':
            nout, pos = _int(buf, pos)
            nin, pos = _int(buf, pos)
            params, _, pos = _tensor(buf, pos)
            fc = params[:nin * nout].reshape(nin, nout)
        else:
            vals = []
            for _ in range(6):
                v, pos = _int(buf, pos)
                vals.append(v)
            pools.append((name, vals))
    if len(convs) != 29 or len(affines) != 29 or fc is None:
        raise ValueError('unexpected dlib network layout: %d convs, %d affines, fc %s'
                         % (len(convs), len(affines), fc is not None))
    return convs, affines, fc, pools


def build_torch(path):
    import torch
    import torch.nn as nn
    import torch.nn.functional as F
    convs, affines, fc, pools = parse(path)
    mp = [v for n, v in pools if n == 'max_pool_2'][0]

    def conv(i):
        c = convs[i]
        m = nn.Conv2d(c['w'].shape[1], c['w'].shape[0], c['w'].shape[2:], stride=c['stride'], padding=c['pad'])
        m.weight.data = torch.from_numpy(c['w'].copy())
        m.bias.data = torch.from_numpy(c['b'].copy())
        g, b = affines[i]
        # fold the affine (y = g x + b) into the conv
        m.weight.data *= torch.from_numpy(g.copy()).view(-1, 1, 1, 1)
        m.bias.data = m.bias.data * torch.from_numpy(g.copy()) + torch.from_numpy(b.copy())
        return m

    class DlibFaceNet(nn.Module):
        def __init__(self):
            super().__init__()
            self.stem = conv(0)
            self.pool = nn.MaxPool2d(mp[:2], mp[2:4], mp[4:6])
            self.blocks = nn.ModuleList()
            self.down = []
            for i in range(1, 29, 2):
                self.blocks.append(nn.ModuleList([conv(i), conv(i + 1)]))
                self.down.append(convs[i]['stride'] != (1, 1))
            self.fc = nn.Linear(fc.shape[0], fc.shape[1], bias=False)
            self.fc.weight.data = torch.from_numpy(fc.T.copy())

        def forward(self, x):
            x = self.pool(F.relu(self.stem(x)))
            for (c1, c2), down in zip(self.blocks, self.down):
                y = c2(F.relu(c1(x)))
                if down:
                    s = F.avg_pool2d(x, 2, 2)
                    # dlib add_prev: zero-pad both to the larger shape (extra rows/cols/channels at the end)
                    dc, dh, dw = y.shape[1] - s.shape[1], s.shape[2] - y.shape[2], s.shape[3] - y.shape[3]
                    s = F.pad(s, (0, max(0, -dw), 0, max(0, -dh), 0, max(0, dc)))
                    y = F.pad(y, (0, max(0, dw), 0, max(0, dh), 0, max(0, -dc)))
                    x = F.relu(y + s)
                else:
                    x = F.relu(y + x)
            return self.fc(x.mean(dim=(2, 3)))

    return DlibFaceNet().eval()


def preprocess(chips_rgb):
    """(N, 150, 150, 3) uint8 RGB chips -> (N, 3, 150, 150) float32 network input."""
    a = np.asarray(chips_rgb, np.float32)
    a = (a - np.array(INPUT_MEAN_RGB, np.float32)) / 256.0
    return np.ascontiguousarray(a.transpose(0, 3, 1, 2))
