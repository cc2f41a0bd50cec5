//! What the particles and the surface style draw with: target formats, how a pipeline uses the
//! depth-stencil target, and the render pipelines over the particle buffer and full-screen passes.

use crate::sim::params::Particle;

pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The surface style's depth: its stencil marks the fluid's pixels, so the full-screen passes
/// after the splats shade those alone.
pub(crate) const MASKED_DEPTH_FORMAT: wgpu::TextureFormat =
    wgpu::TextureFormat::Depth24PlusStencil8;
/// The stencil value of the pixels the fluid covers (zero elsewhere).
pub(crate) const FLUID_STENCIL: u32 = 1;

/// How a pipeline uses the frame's depth-stencil target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DepthUse {
    /// Not at all: the pass has no depth attachment.
    None,
    /// Depth-tested and written in a target of this format.
    Tested(wgpu::TextureFormat),
    /// Depth-tested in a target of this format, not written.
    TestedUnwritten(wgpu::TextureFormat),
    /// Depth-tested and written, and the stencil set to FLUID_STENCIL wherever a fragment is
    /// kept (the masked format).
    TestedMarkingFluid,
    /// Drawn only where the stencil is FLUID_STENCIL; depth neither tested nor written.
    FluidOnly,
}

/// One vertex of a face: position, the face's normal, its checker size (0: plain) and its
/// opacity (1: opaque).
pub(crate) type FaceVertex = [f32; 8];

/// A pipeline drawing faces (`FaceVertex` triangles) with the entry points `stages` (vertex,
/// fragment), blended and depth-tested as given.
pub(crate) fn face_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::BindGroupLayout,
    (label, stages): (&'static str, (&'static str, &'static str)),
    blend: Option<wgpu::BlendState>,
    depth: DepthUse,
) -> wgpu::RenderPipeline {
    let attributes = wgpu::vertex_attr_array![
        0 => Float32x3,
        1 => Float32x3,
        2 => Float32,
        3 => Float32
    ];
    render_pipeline(
        device,
        module,
        &[layout],
        PipelineSpec {
            label,
            vertex: stages.0,
            fragment: stages.1,
            buffer: Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<FaceVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            }),
            topology: wgpu::PrimitiveTopology::TriangleList,
            format: COLOR_FORMAT,
            blend,
            depth,
        },
    )
}

/// Vertices of one impostor: a triangle strip over its square.
pub(crate) const IMPOSTOR_VERTICES: u32 = 4;

/// Which vertex stage draws the impostors: `vs_main` reads what the colours need, `vs_shape`
/// only the position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ImpostorVertex {
    Coloured,
    Shape,
}

/// A pipeline drawing every particle's impostor (the simulation's particle buffer read directly
/// as instance data) with `fragment` into a target of `format`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sphere_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &[&wgpu::BindGroupLayout],
    label: &'static str,
    vertex: ImpostorVertex,
    fragment: &'static str,
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
    depth: DepthUse,
) -> wgpu::RenderPipeline {
    let attributes = impostor_attributes();
    let (entry, attributes) = match vertex {
        ImpostorVertex::Coloured => ("vs_main", &attributes[..]),
        ImpostorVertex::Shape => ("vs_shape", &attributes[..2]),
    };
    render_pipeline(
        device,
        module,
        layouts,
        PipelineSpec {
            label,
            vertex: entry,
            fragment,
            buffer: Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Particle>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes,
            }),
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            format,
            blend,
            depth,
        },
    )
}

/// What the impostors' vertex stage reads of each particle, straight from the particle buffer:
/// the shape's stage the first two (where it is, and whether it was removed).
fn impostor_attributes() -> [wgpu::VertexAttribute; 5] {
    [
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x3,
            offset: std::mem::offset_of!(Particle, position) as u64,
            shader_location: 0,
        },
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Uint32,
            offset: std::mem::offset_of!(Particle, flags) as u64,
            shader_location: 4,
        },
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x3,
            offset: std::mem::offset_of!(Particle, velocity) as u64,
            shader_location: 1,
        },
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32,
            offset: std::mem::offset_of!(Particle, pressure) as u64,
            shader_location: 2,
        },
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32,
            offset: std::mem::offset_of!(Particle, density) as u64,
            shader_location: 3,
        },
    ]
}

/// What a render pipeline of the renderer is: its entry points, vertex buffer (none for a
/// full-screen pass), target format, blending and whether it is depth-tested.
pub(crate) struct PipelineSpec<'a> {
    pub label: &'static str,
    pub vertex: &'static str,
    pub fragment: &'static str,
    pub buffer: Option<wgpu::VertexBufferLayout<'a>>,
    pub topology: wgpu::PrimitiveTopology,
    pub format: wgpu::TextureFormat,
    pub blend: Option<wgpu::BlendState>,
    pub depth: DepthUse,
}

/// A render pipeline of `module` over bind groups `layouts`, as `spec` says.
pub(crate) fn render_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &[&wgpu::BindGroupLayout],
    spec: PipelineSpec<'_>,
) -> wgpu::RenderPipeline {
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(spec.label),
        bind_group_layouts: &layouts.iter().map(|l| Some(*l)).collect::<Vec<_>>(),
        immediate_size: 0,
    });
    let buffers: Vec<Option<wgpu::VertexBufferLayout<'_>>> =
        spec.buffer.into_iter().map(Some).collect();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(spec.vertex),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: spec.topology,
            ..Default::default()
        },
        depth_stencil: depth_stencil_state(spec.depth),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(spec.fragment),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: spec.format,
                blend: spec.blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn depth_stencil_state(depth: DepthUse) -> Option<wgpu::DepthStencilState> {
    let stencil_face = |compare, pass_op| wgpu::StencilFaceState {
        compare,
        fail_op: wgpu::StencilOperation::Keep,
        depth_fail_op: wgpu::StencilOperation::Keep,
        pass_op,
    };
    let stencil = |compare, pass_op, write_mask| wgpu::StencilState {
        front: stencil_face(compare, pass_op),
        back: stencil_face(compare, pass_op),
        read_mask: 0xff,
        write_mask,
    };
    let state = |format, tested: bool, stencil| wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(tested),
        depth_compare: Some(if tested {
            wgpu::CompareFunction::Less
        } else {
            wgpu::CompareFunction::Always
        }),
        stencil,
        bias: Default::default(),
    };
    match depth {
        DepthUse::None => None,
        DepthUse::Tested(format) => Some(state(format, true, Default::default())),
        DepthUse::TestedUnwritten(format) => Some(wgpu::DepthStencilState {
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Less),
            ..state(format, true, Default::default())
        }),
        DepthUse::TestedMarkingFluid => Some(state(
            MASKED_DEPTH_FORMAT,
            true,
            stencil(
                wgpu::CompareFunction::Always,
                wgpu::StencilOperation::Replace,
                0xff,
            ),
        )),
        DepthUse::FluidOnly => Some(state(
            MASKED_DEPTH_FORMAT,
            false,
            stencil(
                wgpu::CompareFunction::Equal,
                wgpu::StencilOperation::Keep,
                0,
            ),
        )),
    }
}
