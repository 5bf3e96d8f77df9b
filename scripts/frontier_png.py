#!/usr/bin/env python3
# Turns the decider's frontier dumps (MFNP_DEBUG_FRONTIER_DIR, see
# decider/src/process/frontier_dump.rs) into PNGs next to them: grey explored, blue obstacles,
# red frontier, stairs by height (cyan level, orange above the floor, violet below), green the agent, magenta the best candidate, yellow the others.
#   python3 scripts/frontier_png.py DIR/*.bin
import sys, struct, zlib, glob, os
def png(path, w, h, rgb):
    raw = b''.join(b'\x00' + bytes(rgb[y*w*3:(y+1)*w*3]) for y in range(h))
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    open(path, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw, 6)) + chunk(b'IEND', b''))
for f in sys.argv[1:]:
    b = open(f, 'rb').read()
    rows, cols, ar, ac = struct.unpack('<4I', b[:16]); n = rows*cols
    obs = b[16:16+n]; exp = b[16+n:16+2*n]; fr = b[16+2*n:16+3*n]; st = b[16+3*n:16+4*n]
    sh = b[16+4*n:16+5*n]  # stair height codes: 128 + h/0.05 m, 0 = none
    cands = [struct.unpack('<3I', b[16+5*n+12*i:16+5*n+12*i+12]) for i in range((len(b)-16-5*n)//12)]
    rgb = bytearray(3*n)
    for i in range(n):
        c = (40,40,40)
        if exp[i] > 0: c = (200,200,200)
        if obs[i] > 0: c = (0,0,180)
        if fr[i]: c = (255,0,0)
        if st[i] > 0:
            h = (sh[i] - 128) * 0.05 if sh[i] else 0.0
            c = (0,220,255) if abs(h) <= 0.4 else ((255,min(255,int(100+h*50)),0) if h > 0 else (min(255,int(150-h*35)),0,255))
        rgb[3*i:3*i+3] = bytes(c)
    def mark(r, c, col, k=3):
        for rr in range(max(0,r-k), min(rows,r+k+1)):
            for cc in range(max(0,c-k), min(cols,c+k+1)):
                rgb[3*(rr*cols+cc):3*(rr*cols+cc)+3] = bytes(col)
    mark(ar, ac, (0,200,0), 4)
    for j,(r,c,sz) in enumerate(cands): mark(r, c, (255,200,0) if j else (255,0,255), 2)
    idx=[i for i in range(n) if exp[i]>0 or obs[i]>0]
    r0=max(0,min(i//cols for i in idx)-10); r1=min(rows,max(i//cols for i in idx)+10)
    c0=max(0,min(i%cols for i in idx)-10); c1=min(cols,max(i%cols for i in idx)+10)
    S=3; W=(c1-c0)*S; H=(r1-r0)*S; out=bytearray(3*W*H)
    for y in range(H):
        for x in range(W):
            j=3*((r0+y//S)*cols+c0+x//S); out[3*(y*W+x):3*(y*W+x)+3]=rgb[j:j+3]
    png(f[:-4]+'.png', W, H, out)
    print(f, sum(1 for v in st if v>0), sum(1 for v in st if v>=2), rows, cols, len(cands), cands[:5])
