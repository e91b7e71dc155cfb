from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.gearbox_config import GearboxConfig
from ...models.modal_response_200 import ModalResponse200
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: GearboxConfig,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/api/v1/modal",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ModalResponse200 | Problem | None:
    if response.status_code == 200:
        response_200 = ModalResponse200.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 408:
        response_408 = Problem.from_dict(response.json())

        return response_408

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ModalResponse200 | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: GearboxConfig,
) -> Response[ModalResponse200 | Problem]:
    """Modal analysis of a configuration: the same JSON as `rattle modal` (modes by increasing
    frequency, mesh frequencies, the reference films used).

    Args:
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModalResponse200 | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    body: GearboxConfig,
) -> ModalResponse200 | Problem | None:
    """Modal analysis of a configuration: the same JSON as `rattle modal` (modes by increasing
    frequency, mesh frequencies, the reference films used).

    Args:
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModalResponse200 | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: GearboxConfig,
) -> Response[ModalResponse200 | Problem]:
    """Modal analysis of a configuration: the same JSON as `rattle modal` (modes by increasing
    frequency, mesh frequencies, the reference films used).

    Args:
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModalResponse200 | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: GearboxConfig,
) -> ModalResponse200 | Problem | None:
    """Modal analysis of a configuration: the same JSON as `rattle modal` (modes by increasing
    frequency, mesh frequencies, the reference films used).

    Args:
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModalResponse200 | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
